// Randomized input fuzz (issue 7) of sim/scene/scene.cpp (parseScene, applyOverride) and
// sim/scene/compile_scene.cpp: mutated presets and inline scenes (byte flips, truncations, deleted
// and duplicated lines, swapped values, huge / negative / NaN numbers, wrong types) and random
// --set assignments. Every case ends in a SceneError or a Model whose first steps stay finite.
// Deterministic seeds; SceneFuzz runs a few thousand cases, SceneFuzzStress many more.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "sim/errors.h"
#include "sim/scene/compile_scene.h"
#include "sim/scene/scene.h"
#include "sim/step.h"

namespace vibrobed::sim {
namespace {

namespace fs = std::filesystem;

const char* kInline[] = {
    R"(
[[species]]
name = "glass"
radius = 100e-6
count = 20
[box]
size = [2e-3, 1e-3, 4e-3]
[vibration]
frequency = 50
gamma = 3
[contact]
normal_stiffness = 50
friction = 0.2
[time]
integrator = "verlet"
)",
    R"(
[box]
size = [1.2e-3, 0.6e-3, 3e-3]
walls = ["x-", "x+", "y-", "y+", "z-"]
[[species]]
name = "a"
density = 8900
radius = 60e-6
radius_sigma = 5e-6
count = 15
[[species]]
name = "b"
radius = 60e-6
count = 15
[[contact.pair]]
species = ["a", "b"]
friction = 0.3
[[contact.wall]]
species = "a"
restitution_normal = 0.5
[gas]
pressure = 101325
cells = [4, 1, 10]
boundary.bottom = "inflow"
boundary.bottom_velocity = 0.05
boundary.top = "pressure"
[vibration]
frequency = 40
amplitude = 0.1e-3
)",
    R"(
[box]
size = [2e-3, 1e-3, 3e-3]
[box.rough_walls]
faces = ["x-", "x+"]
radius = 100e-6
[[species]]
radius = 100e-6
count = 10
[packing]
mode = "layered"
settle_time = 0.001
[neighbor]
skin = 20e-6
[check]
max_overlap = 0.2
)",
};

// the presets with their particle counts cut to at most 40 per species (compiling stays fast)
std::vector<std::string> seedScenes() {
  std::vector<std::string> out(std::begin(kInline), std::end(kInline));
  for (const auto& e : fs::directory_iterator(fs::path(VIBROBED_ASSETS_DIR) / "scenes")) {
    std::ifstream in(e.path());
    std::stringstream ss;
    ss << in.rdbuf();
    Scene s = parseScene(ss.str(), e.path().string());
    if (toml::array* species = s.root["species"].as_array())
      for (toml::node& sp : *species)
        if (toml::table* t = sp.as_table()) t->insert_or_assign("count", 40);
    std::ostringstream text;
    text << s.root;
    out.push_back(text.str());
  }
  return out;
}

const char* kKeys[] = {
    "scene.seed", "box.size", "box.walls", "box.rough_walls.radius", "box.rough_walls.spacing", "species[0].radius",
    "species[0].radius_sigma", "species[0].density", "species[0].count", "species[1].count", "contact.normal_stiffness",
    "contact.tangential_stiffness", "contact.restitution_normal", "contact.friction", "vibration.frequency",
    "vibration.amplitude", "vibration.gamma", "vibration.start_time", "physics.gravity", "time.steps_per_contact",
    "time.particle_step", "time.integrator", "gas.pressure", "gas.viscosity", "gas.cells", "gas.time_step",
    "gas.temperature", "gas.molar_mass", "gas.tolerance", "gas.max_iterations", "gas.min_void_fraction",
    "gas.boundary.top", "gas.boundary.bottom_velocity", "neighbor.skin", "check.max_overlap", "check.strict_overlap",
    "packing.candidates", "packing.settle_time", "output.interval", "gas.enabled", "nonsense.key", "box", "species"};

// a random TOML value: huge, tiny, negative, non-finite, zero, wrong types, malformed
std::string randomValue(std::mt19937_64& rng) {
  static const char* fixed[] = {"1e308", "-1e308", "1e-308", "5e-324", "nan", "-nan", "inf", "-inf", "0", "-0",
                                "-1", "1", "2147483648", "-2147483649", "9223372036854775807", "1e6", "1e9",
                                "\"text\"", "\"\"", "true", "false", "[]", "[1, 2]", "[1, 2, 3]", "[0, 0, 0]",
                                "[-1, 1, 1]", "[1e9, 1e9, 1e9]", "[4096, 4096, 4096]", "[\"x-\"]", "{}", "{a = 1}",
                                "[[1]]", "1979-05-27", "[1,", "\"unterminated", "0x10", "1_000", "+inf", "3.5"};
  std::uniform_int_distribution<int> pick(0, 3);
  switch (pick(rng)) {
    case 0: return fixed[std::uniform_int_distribution<size_t>(0, std::size(fixed) - 1)(rng)];
    case 1: return formatNumber(std::pow(10.0, std::uniform_real_distribution<double>(-12, 12)(rng)));
    case 2: return formatNumber(-std::pow(10.0, std::uniform_real_distribution<double>(-12, 12)(rng)));
    default: return std::to_string(std::uniform_int_distribution<int>(-5, 5000)(rng));
  }
}

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) lines.push_back(line);
  return lines;
}

std::string joinLines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

std::string mutate(const std::string& text, std::mt19937_64& rng) {
  std::string s = text;
  const int n = std::uniform_int_distribution<int>(1, 3)(rng);
  for (int k = 0; k < n; ++k) {
    std::vector<std::string> lines = splitLines(s);
    if (lines.empty() || s.empty()) return s;
    const size_t li = std::uniform_int_distribution<size_t>(0, lines.size() - 1)(rng);
    const size_t lj = std::uniform_int_distribution<size_t>(0, lines.size() - 1)(rng);
    switch (std::uniform_int_distribution<int>(0, 7)(rng)) {
      case 0:  // byte flip
        s[std::uniform_int_distribution<size_t>(0, s.size() - 1)(rng)] = static_cast<char>(rng() & 0xff);
        continue;
      case 1:  // truncation
        s.resize(std::uniform_int_distribution<size_t>(0, s.size() - 1)(rng));
        continue;
      case 2: lines.erase(lines.begin() + li); break;              // deleted line
      case 3: lines.insert(lines.begin() + li, lines[lj]); break;  // duplicated line (keys, tables)
      case 4: {                                                    // swapped values of two assignments
        const size_t ei = lines[li].find('='), ej = lines[lj].find('=');
        if (ei != std::string::npos && ej != std::string::npos) {
          const std::string vi = lines[li].substr(ei + 1), vj = lines[lj].substr(ej + 1);
          lines[li] = lines[li].substr(0, ei + 1) + vj;
          lines[lj] = lines[lj].substr(0, ej + 1) + vi;
        }
        break;
      }
      case 5:
      case 6: {  // a value replaced by a huge / negative / NaN / wrongly typed one
        const size_t e = lines[li].find('=');
        if (e != std::string::npos) lines[li] = lines[li].substr(0, e + 1) + " " + randomValue(rng);
        break;
      }
      default:  // a known key set to a random value (table and dotted keys via an override line)
        lines.push_back(std::string(kKeys[std::uniform_int_distribution<size_t>(0, std::size(kKeys) - 1)(rng)]) + " = " +
                        randomValue(rng));
        break;
    }
    s = joinLines(lines);
  }
  return s;
}

struct Tally {
  int models = 0, errors = 0, skipped = 0, stepped = 0, instabilities = 0;
};

// scenes valid but too big to compile in a fuzz loop (they are legal: not an error)
bool tooBigToTry(const Scene& s) {
  long long particles = 0;
  if (const toml::array* species = s.root["species"].as_array())
    for (const toml::node& sp : *species)
      if (const toml::table* t = sp.as_table())
        if (auto c = (*t)["count"].value<int64_t>()) particles += std::max<int64_t>(0, *c);
  if (particles > 3000) return true;
  if (const toml::array* cells = s.root["gas"]["cells"].as_array()) {
    double n = 1;
    for (const toml::node& c : *cells) n *= std::max(1.0, c.value<double>().value_or(1.0));
    if (n > 2e5) return true;
  } else if (s.root["gas"].as_table()) {
    // no gas.cells: the default grid of ~3.3e-4 x box depth x 4e-4 m cells (compile_gas.cpp), which
    // a large box (the impact preset without its cells line) makes millions of cells
    const toml::array* size = s.root["box"]["size"].as_array();
    if (size && size->size() == 3) {
      const double lx = (*size)[0].value<double>().value_or(0), lz = (*size)[2].value<double>().value_or(0);
      if (std::isfinite(lx) && std::isfinite(lz) && (lx / 3.3e-4) * (lz / 4.0e-4) > 2e5) return true;
    }
  }
  return false;
}

// compile; a Model must then step up to 10 gas steps / 3e4 particle steps without a NaN
void compileAndStep(Scene& scene, Tally& tally) {
  if (tooBigToTry(scene)) {
    ++tally.skipped;
    return;
  }
  Compiled c;
  try {
    c = compileScene(scene);
  } catch (const SceneError& e) {
    ++tally.errors;
    EXPECT_FALSE(e.key.empty()) << e.what();
    return;
  }
  ++tally.models;
  Model& m = c.model;
  EXPECT_TRUE(m.particleTimeStep > 0 && std::isfinite(m.particleTimeStep));
  EXPECT_GE(m.particleStepsPerGasStep, 1);
  const double work = double(m.particleStepsPerGasStep) * std::max(1, c.state.nParticles);
  if (work > 3e4) return;
  ++tally.stepped;
  Workspace w;
  prepareWorkspace(m, c.state, w, 1);
  const int steps = std::max(1, std::min(10, int(3e4 / work)));
  try {
    for (int k = 0; k < steps; ++k) step(m, c.state, w);
  } catch (const Instability& e) {
    ++tally.instabilities;
    EXPECT_NE(e.check, "finite") << "a compiled model produced a NaN: " << e.what();
    EXPECT_NE(e.check, "gas_density") << e.what();
  }
  for (int i = 0; i < c.state.nParticles; ++i)
    ASSERT_TRUE(std::isfinite(norm(c.state.position[i]) + norm(c.state.velocity[i]))) << "particle " << i;
}

void fuzzSceneFiles(int cases, unsigned seed) {
  const std::vector<std::string> seeds = seedScenes();
  std::mt19937_64 rng(seed);
  Tally tally;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < cases; ++k) {
    const std::string text = mutate(seeds[k % seeds.size()], rng);
    SCOPED_TRACE("case " + std::to_string(k) + ":\n" + text);
    Scene scene;
    try {
      scene = parseScene(text, "fuzz.toml");
    } catch (const SceneError& e) {
      ++tally.errors;
      EXPECT_EQ(e.key, "(syntax)");
      continue;
    }
    compileAndStep(scene, tally);
    if (::testing::Test::HasFatalFailure()) return;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%d mutated scenes (seed %u): %d models (%d stepped, %d stopped by an instability), %d SceneErrors, "
              "%d skipped as too big, %.2f s\n",
              cases, seed, tally.models, tally.stepped, tally.instabilities, tally.errors, tally.skipped, wall);
  EXPECT_GT(tally.models, cases / 40);
}

void fuzzOverrides(int cases, unsigned seed) {
  const std::vector<std::string> seeds = seedScenes();
  std::mt19937_64 rng(seed);
  static const char* oddKeys[] = {"", "=", ".", "a..b", ".x", "x.", "species[0]", "species[9].radius", "box.size.x",
                                  "species[0].radius.x", "gas.boundary", "[gas]", "a b", "vibration. frequency",
                                  "vibration.frequency\n", "\xff\xfe", "contact.pair[0].friction"};
  Tally tally;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < cases; ++k) {
    Scene scene = parseScene(seeds[k % seeds.size()], "seed.toml");
    const int n = std::uniform_int_distribution<int>(1, 3)(rng);
    std::string log;
    try {
      for (int j = 0; j < n; ++j) {
        const bool odd = std::uniform_int_distribution<int>(0, 5)(rng) == 0;
        const std::string key = odd ? oddKeys[std::uniform_int_distribution<size_t>(0, std::size(oddKeys) - 1)(rng)]
                                    : kKeys[std::uniform_int_distribution<size_t>(0, std::size(kKeys) - 1)(rng)];
        const std::string assignment = std::uniform_int_distribution<int>(0, 9)(rng) == 0 ? key : key + "=" + randomValue(rng);
        log += "--set '" + assignment + "' ";
        applyOverride(scene, assignment);
      }
    } catch (const SceneError& e) {
      ++tally.errors;
      EXPECT_FALSE(e.key.empty() && e.allowed.empty()) << e.what();
      continue;
    }
    SCOPED_TRACE("case " + std::to_string(k) + ": " + log);
    compileAndStep(scene, tally);
    if (::testing::Test::HasFatalFailure()) return;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%d --set sequences (seed %u): %d models (%d stepped, %d stopped by an instability), %d SceneErrors, "
              "%d skipped as too big, %.2f s\n",
              cases, seed, tally.models, tally.stepped, tally.instabilities, tally.errors, tally.skipped, wall);
  EXPECT_GT(tally.models, cases / 40);
}

TEST(SceneFuzz, MutatedSceneFiles) { fuzzSceneFiles(2000, 7); }
TEST(SceneFuzz, SetOverrides) { fuzzOverrides(1000, 11); }
TEST(SceneFuzzStress, MutatedSceneFiles) { fuzzSceneFiles(30000, 1234); }
TEST(SceneFuzzStress, SetOverrides) { fuzzOverrides(15000, 4321); }

}  // namespace
}  // namespace vibrobed::sim
