// stats.csv / summary.json writers (issue: headless CLI). Rows are flushed one at a time, so an
// interrupted or unstable run leaves only complete rows; JSON goes through a temp file.
#include "app/run_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sim/analysis/bed_stats.h"
#include "sim/gas/flow_solver.h"

namespace vibrobed::app {

namespace {

std::string statsHeader(const sim::Model& model) {
  std::string h = "t,box_z,kinetic_energy,rotational_energy,max_overlap_ratio";
  for (const sim::Species& s : model.species) h += ",mean_height_" + s.name;
  h += ",h_rel,bed_height,bed_gap,neighbor_rebuilds";
  for (int k = 0; k < model.nSpecies; ++k)
    if (!model.isIntruder(k)) h += ",granular_temperature_" + model.species[k].name;
  if (sim::hasTwoDensities(model)) h += ",granular_temperature_ratio";
  if (model.gas.enabled) h += ",gas_mass,gas_mass_change,pressure_iterations,max_mass_defect,bed_pressure_drop";
  return h;
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string c; std::getline(in, c, ',');) cells.push_back(c);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

}  // namespace

StatsWriter::StatsWriter(const std::string& path, const sim::Model& model) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot write " + path);
  std::fprintf(file_, "%s\n", statsHeader(model).c_str());
  std::fflush(file_);
}

StatsWriter::StatsWriter(const std::string& path, const sim::Model& model, int keepRows) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("--resume: " + path + " is missing (the checkpoint's run wrote it)");
  const std::string header = statsHeader(model);
  const std::vector<std::string> columns = splitCsv(header);
  std::vector<int> from;  // for each column of this build, its place in the file's rows (-1: new)
  std::string line, kept;
  int lines = 0;
  size_t oldCount = 0;
  while (lines < keepRows + 1 && std::getline(in, line)) {
    if (lines == 0) {
      kept += header + "\n";
      ++lines;
      if (line == header) continue;
      // a run begun by an earlier build: every column it wrote must still be written; the ones
      // added since stay empty in the rows before the checkpoint
      const std::vector<std::string> old = splitCsv(line);
      oldCount = old.size();
      std::string gone;
      for (const std::string& c : old)
        if (std::find(columns.begin(), columns.end(), c) == columns.end()) gone += (gone.empty() ? "" : ", ") + c;
      if (!gone.empty())
        throw std::runtime_error("--resume: " + path + " has columns this scene does not write (" + gone +
                                 "): it was written for another scene or by another build");
      for (const std::string& c : columns) {
        const size_t at = std::find(old.begin(), old.end(), c) - old.begin();
        from.push_back(at < old.size() ? int(at) : -1);
        if (at == old.size()) added_.push_back(c);
      }
      continue;
    }
    if (!from.empty()) {
      const std::vector<std::string> cells = splitCsv(line);
      if (cells.size() != oldCount)
        throw std::runtime_error("--resume: " + path + " row " + std::to_string(lines) + " has " +
                                 std::to_string(cells.size()) + " cells, its header " + std::to_string(oldCount));
      std::string row;
      for (size_t k = 0; k < from.size(); ++k) row += (k ? "," : "") + (from[k] >= 0 ? cells[from[k]] : std::string());
      line = row;
    }
    kept += line + "\n";
    ++lines;
  }
  in.close();
  if (lines < keepRows + 1)
    throw std::runtime_error("--resume: " + path + " has " + std::to_string(std::max(lines - 1, 0)) + " rows, the checkpoint " +
                             std::to_string(keepRows));
  writeFileAtomically(path, kept);
  file_ = std::fopen(path.c_str(), "a");
  if (!file_) throw std::runtime_error("cannot write " + path);
  rows_ = keepRows;
}

StatsWriter::~StatsWriter() {
  if (file_) std::fclose(file_);
}

void StatsWriter::writeRow(const sim::Model& model, const sim::State& state, const sim::Workspace& work) {
  const sim::BedStats b = sim::computeBedStats(model, state);
  std::fprintf(file_, "%.9g,%.9g,%.9g,%.9g,%.6g", b.time, b.boxZ, b.kineticEnergy, b.rotationalEnergy,
               work.maxOverlapRatio);
  for (double h : b.meanHeight) std::fprintf(file_, ",%.9g", h);
  std::fprintf(file_, ",%.9g,%.9g,%.9g,%lld", b.hRel, b.bedHeight, b.bedBottom, work.neighbors.builds);
  for (int k = 0; k < model.nSpecies; ++k)
    if (!model.isIntruder(k)) std::fprintf(file_, ",%.6g", b.granularTemperature[k]);
  if (sim::hasTwoDensities(model)) std::fprintf(file_, ",%.6g", b.temperatureRatioLocal);
  if (model.gas.enabled) {
    const sim::GasStats g = sim::gasStats(model, state, work);
    std::fprintf(file_, ",%.12g,%.6g,%d,%.6g,%.9g", g.mass, g.relativeMassChange, g.pressureIterations, g.maxMassDefect,
                 g.bedPressureDrop);
  }
  std::fprintf(file_, "\n");
  std::fflush(file_);
  ++rows_;
}

std::string endTimeOverride(double seconds) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "time.end=%.17g", seconds);
  return buf;
}

std::string jsonEscape(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\', o += c;
    else if (c == '\n') o += "\\n";
    else if (static_cast<unsigned char>(c) < 0x20) o += ' ';
    else o += c;
  }
  return o + "\"";
}

void JsonObject::add(const std::string& key, const std::string& value) { items_.push_back({key, jsonEscape(value)}); }
void JsonObject::add(const std::string& key, double value) {
  std::ostringstream s;
  s.precision(10);
  if (std::isfinite(value)) s << value;
  else s << "null";  // never a NaN in an output file
  items_.push_back({key, s.str()});
}
void JsonObject::add(const std::string& key, long long value) { items_.push_back({key, std::to_string(value)}); }
void JsonObject::add(const std::string& key, bool value) { items_.push_back({key, value ? "true" : "false"}); }
void JsonObject::addRaw(const std::string& key, const std::string& json) { items_.push_back({key, json}); }
void JsonObject::setRaw(const std::string& key, const std::string& json) {
  for (auto& item : items_)
    if (item.first == key) {
      item.second = json;
      return;
    }
  addRaw(key, json);
}

std::optional<std::string> summaryRawValue(const std::string& json, const std::string& key) {
  const std::string start = "\n  " + jsonEscape(key) + ": ";
  const size_t at = json.find(start);
  if (at == std::string::npos) return std::nullopt;
  const size_t begin = at + start.size(), end = json.find('\n', begin);
  if (end == std::string::npos) return std::nullopt;
  std::string v = json.substr(begin, end - begin);
  if (!v.empty() && v.back() == ',') v.pop_back();
  return v;
}

std::string JsonObject::str() const {
  std::string o = "{\n";
  for (size_t k = 0; k < items_.size(); ++k)
    o += "  " + jsonEscape(items_[k].first) + ": " + items_[k].second + (k + 1 < items_.size() ? ",\n" : "\n");
  return o + "}\n";
}

void JsonObject::write(const std::string& path) const { writeFileAtomically(path, str()); }

void writeFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    out << text;
    if (!out.flush()) throw std::runtime_error("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace vibrobed::app
