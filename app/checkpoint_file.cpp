// DIR/checkpoint.bin (app/checkpoint_file.h).
#include "app/checkpoint_file.h"

#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "app/run_output.h"
#include "sim/archive.h"
#include "sim/scene/scene.h"

namespace vibrobed::app {

namespace {

constexpr char kMagic[8] = {'V', 'B', 'C', 'K', 'P', 'T', '0', '2'};  // 02: split-half field averages

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::uint64_t sceneFingerprint(const std::string& scenePath, const std::vector<std::string>& sets) {
  // the parsed scene, so that comments, blank lines and key order do not count; toml++ tables are
  // sorted maps, so the printed form is canonical
  sim::Scene scene = sim::loadScene(scenePath);
  for (const std::string& s : sets) sim::applyOverride(scene, s);
  if (toml::table* time = scene.root["time"].as_table()) time->erase("end");
  std::ostringstream text;
  text << toml::toml_formatter(scene.root, toml::format_flags::none);
  const std::string canonical = text.str();
  return sim::fnv1a(canonical.data(), canonical.size());
}

void writeCheckpointFile(const std::string& path, std::uint64_t fingerprint, const std::string& payload) {
  sim::ArchiveWriter w;
  for (char c : kMagic) w.pod(c);
  w.pod(fingerprint);
  w.str(payload);
  w.pod(sim::fnv1a(payload.data(), payload.size()));
  writeFileAtomically(path, w.bytes());
}

std::string readCheckpointFile(const std::string& path, std::uint64_t fingerprint, const std::string& context) {
  std::ifstream probe(path, std::ios::binary);
  if (!probe)
    throw std::runtime_error(context + ": no checkpoint " + path +
                             " (`vibrobed run --checkpoint-every S` or the GUI's Save state writes one)");
  const std::string bytes = readAll(path);
  try {
    sim::ArchiveReader r(bytes);
    char magic[8];
    if (bytes.size() < sizeof magic) throw std::runtime_error("not a vibrobed checkpoint (" + std::to_string(bytes.size()) + " bytes)");
    for (char& c : magic) r.pod(c);
    if (std::memcmp(magic, kMagic, sizeof magic) != 0) throw std::runtime_error("not a vibrobed checkpoint (or another format version)");
    std::uint64_t fp = 0, sum = 0;
    r.pod(fp);
    std::string payload;
    r.str(payload);
    r.pod(sum);
    if (!r.atEnd() || sum != sim::fnv1a(payload.data(), payload.size())) throw std::runtime_error("checksum mismatch (corrupt file)");
    if (fp != fingerprint)
      throw std::runtime_error("written for another scene file or other --set overrides; resume with the scene and --set "
                               "options of the run that wrote it (--time, --threads and frame options may differ)");
    return payload;
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(context + ": " + path + ": " + e.what());
  }
}

double runCheckpointTime(const std::string& payload) {
  sim::ArchiveReader in(payload);  // the order of the run's checkpoint (app/headless_run.cpp)
  in.tag("RUNP");
  RunProgress run;
  in.pod(run);
  in.tag("STAT");  // sim/checkpoint.cpp: the State starts with its time
  double time = 0;
  in.pod(time);
  return time;
}

}  // namespace vibrobed::app
