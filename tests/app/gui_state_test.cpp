// GuiSession::saveState / loadState (the GUI's Save state / Load state and `gui --state`): a saved
// session with changed sliders continues bit for bit in a new session, a `vibrobed run` checkpoint
// loads, and a state of another scene is refused with the session left as it was.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "app/gui_session.h"
#include "sim/step.h"
#include "support/beds.h"
#include "support/run_binary.h"
#include "support/temp_folders.h"

namespace {

namespace fs = std::filesystem;
using namespace vibrobed;

// bronze/glass in air, frictional, settled: gas, springs and the vibration phase all carry over
const std::string kBed = vibrobed::test::frictionalBedInAir("gui state", "0.005");

// one folder per process: ctest runs the tests of this file as parallel processes
const std::string kFolder = "vibrobed_gui_state_test_" + std::to_string(::getpid());
const fs::path kDir = fs::temp_directory_path() / kFolder;

fs::path sceneFile() {
  static const bool removedAtExit = (test::tempFolders().paths.push_back(kDir), true);
  (void)removedAtExit;
  return test::writeScene(kFolder, "bed.toml", kBed);
}

void stepN(app::GuiSession& s, int n) {
  for (int k = 0; k < n; ++k) sim::step(s.model, s.state, s.work);
}

}  // namespace

TEST(GuiState, SavedSessionWithChangedControlsContinuesBitForBit) {
  app::GuiSession a;
  a.threads = 1;
  a.load(sceneFile().string(), {});
  stepN(a, 3000);  // into the vibration
  // the sliders: frequency (the phase is kept continuous, t_0 moves), friction, pressure
  a.pending.frequency = 70;
  a.pending.friction = 0.4;
  a.pending.gasPressure = 50000;
  a.pendingChanged = true;
  a.applyPending();
  ASSERT_TRUE(a.controlError.empty()) << a.controlError;
  stepN(a, 1500);
  const fs::path file = kDir / "state.bin";
  a.saveState(file.string());
  const double savedAt = a.state.time;
  stepN(a, 1200);

  app::GuiSession b;
  b.threads = 2;  // another thread count
  b.load(sceneFile().string(), {});
  b.loadState(file.string());
  EXPECT_DOUBLE_EQ(b.model.vibration.frequency, 70);
  EXPECT_DOUBLE_EQ(b.model.vibration.startTime, a.model.vibration.startTime);
  EXPECT_DOUBLE_EQ(b.pending.friction, 0.4);
  EXPECT_DOUBLE_EQ(b.model.gas.initialPressure, 50000);
  stepN(b, 1200);
  std::printf("GUI state (%.1f kB) at t = %.6f s, f = 70 Hz, mu = 0.4, p = 0.5 bar: hash after 1200 more steps "
              "%016llx (never stopped) / %016llx (loaded, 2 threads)\n",
              fs::file_size(file) / 1e3, savedAt, sim::stateHash(a.state),
              sim::stateHash(b.state));
  EXPECT_EQ(sim::stateHash(a.state), sim::stateHash(b.state));
  EXPECT_EQ(a.state.time, b.state.time);
}

TEST(GuiState, LoadsARunCheckpointAndRefusesAnotherScene) {
  const fs::path out = kDir / "run";
  fs::remove_all(out);
  const test::RunResult r = test::runBinary(
      "run " + sceneFile().string() + " --quiet --time 0.01 --checkpoint-every 0.005 --out " + out.string(), "gui_state");
  ASSERT_EQ(r.exitCode, 0) << r.output;

  app::GuiSession s;
  s.threads = 1;
  s.load(sceneFile().string(), {});
  s.loadState((out / "checkpoint.bin").string());
  std::printf("run checkpoint loaded at t = %.6f s, step %lld\n", s.state.time, s.state.step);
  EXPECT_NEAR(s.state.time, 0.01, 1e-9);
  EXPECT_DOUBLE_EQ(s.model.vibration.frequency, 55);
  stepN(s, 100);
  EXPECT_GT(s.state.time, 0.01);

  // the same file in a session of the scene with other overrides: refused, nothing changed
  app::GuiSession other;
  other.threads = 1;
  other.sets = {"species[1].count=250"};
  other.load(sceneFile().string(), other.sets);
  const double t = other.state.time;
  try {
    other.loadState((out / "checkpoint.bin").string());
    ADD_FAILURE() << "a checkpoint of other overrides was loaded";
  } catch (const std::runtime_error& e) {
    std::printf("other --set: %s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("another scene"), std::string::npos);
  }
  EXPECT_EQ(other.state.time, t);
  EXPECT_EQ(other.state.nParticles, 350);
}

// The height plot names the species it compares: bronze/glass by density (h_rel), the S5 red/blue
// beads of one density by size, and nothing for a one-species bed (it used to read "bronze - glass"
// for every scene, a flat 0 for one density).
TEST(GuiState, HeightPlotNamesItsSpecies) {
  sim::Model m;
  const auto add = [&m](const std::string& name, double density, double radius, int count) {
    sim::Species s;
    s.name = name;
    s.density = density;
    s.radius = radius;
    s.count = count;
    m.species.push_back(s);
    m.nSpecies = int(m.species.size());
  };
  const auto expectPair = [&m](int upper, int lower, const std::string& label) {
    const app::HeightPair p = app::heightPair(m);
    std::printf("%s\n", p.label.c_str());
    EXPECT_EQ(p.upper, upper);
    EXPECT_EQ(p.lower, lower);
    EXPECT_EQ(p.label, label);
  };
  add("glass", 2525, 55e-6, 300);
  add("bronze", 8900, 55e-6, 100);
  expectPair(1, 0, "h_rel = <h> bronze - <h> glass [mm]");

  m = sim::Model{};
  add("red", 2525, 1.2365e-3, 750);
  add("blue", 2525, 1.172e-3, 250);
  expectPair(0, 1, "<h> red - <h> blue [mm] (one density: larger - smaller)");

  m = sim::Model{};
  add("glass", 2525, 0.5e-3, 1000);
  EXPECT_LT(app::heightPair(m).upper, 0);
  add("wall beads", 2525, 0.4e-3, 0);  // glued only: no mobile bead to average
  EXPECT_LT(app::heightPair(m).upper, 0);
}
