// `vibrobed run` under stress (issue 7), through the built binary: a run stopped by an instability
// leaves complete stats.csv / summary.json without a "nan" or "inf"; the guard's notices reach
// stderr and summary.json; an unsafe gas step is refused before stepping (exit code 2).
#include <gtest/gtest.h>

#include "support/run_binary.h"
#include "support/temp_folders.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "app/gui_session.h"

#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

using Result = vibrobed::test::RunResult;
using vibrobed::test::readFile;

Result runBinary(const std::string& args) { return vibrobed::test::runBinary(args, "guard_test"); }

// one folder per process: ctest runs the tests of this file as parallel processes, and two of
// them writing the same scene file at once read it half-written
const std::string kFolder = "vibrobed_guard_test_" + std::to_string(::getpid());
const fs::path kDir = fs::temp_directory_path() / kFolder;

fs::path writeScene(const std::string& name, const std::string& text) {
  static const bool removedAtExit = (vibrobed::test::tempFolders().paths.push_back(kDir), true);
  (void)removedAtExit;
  return vibrobed::test::writeScene(kFolder, name, text);
}

// a NaN or an infinity as printf / iostreams would write it
bool hasNonFinite(const std::string& text) {
  static const std::regex bad(R"((^|[^A-Za-z_])[-+]?(nan|inf|infinity)([^A-Za-z_]|$))", std::regex::icase);
  return std::regex_search(text, bad);
}

// Gamma = 25 on soft springs in air: the landing bed overlaps more than 5 % of d
const char* kHard = R"(
[box]
size = [2e-3, 0.6e-3, 6e-3]
[[species]]
name = "glass"
radius = 100e-6
count = 100
[contact]
normal_stiffness = 20
[vibration]
frequency = 55
gamma = 25
[gas]
pressure = 101325
cells = [6, 1, 15]
[output]
interval = 0.001
)";

TEST(HeadlessRunGuard, InstabilityLeavesCompleteFilesWithoutNaN) {
  const fs::path scene = writeScene("hard.toml", kHard);
  const fs::path out = kDir / "hard";
  fs::remove_all(out);
  const Result r = runBinary("run " + scene.string() + " --out " + out.string() + " --quiet --time 0.1");
  std::printf("%s", r.output.c_str());
  EXPECT_EQ(r.exitCode, 3);
  EXPECT_NE(r.output.find("notice: contact.normal_stiffness: expected overlap"), std::string::npos);
  EXPECT_NE(r.output.find("check 'overlap' failed"), std::string::npos);
  const std::string csv = readFile(out / "stats.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  EXPECT_FALSE(hasNonFinite(csv));
  std::stringstream lines(csv);
  std::string header, line;
  std::getline(lines, header);
  const auto fields = std::count(header.begin(), header.end(), ',');
  int rows = 0;
  while (std::getline(lines, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), fields) << line;
    ++rows;
  }
  EXPECT_GT(rows, 2);
  const std::string json = readFile(out / "summary.json");
  EXPECT_FALSE(hasNonFinite(json)) << json;
  EXPECT_NE(json.find("\"status\": \"unstable\""), std::string::npos);
  EXPECT_NE(json.find("\"diagnosis\": \"instability: check 'overlap'"), std::string::npos);
  EXPECT_NE(json.find("\"notices\": [\"contact.normal_stiffness"), std::string::npos);
  EXPECT_NE(json.find("\"stats_rows\": " + std::to_string(rows)), std::string::npos);
  EXPECT_EQ(json.substr(json.size() - 2), "}\n");
}

TEST(HeadlessRunGuard, UnsafeGasStepIsRefusedBeforeStepping) {
  const fs::path scene = writeScene("thin.toml", std::string(kHard) + "[check]\nmax_overlap = 0.5\n");
  const fs::path out = kDir / "thin";
  fs::remove_all(out);
  const Result r = runBinary("run " + scene.string() + " --set gas.pressure=1013 --set gas.time_step=2.5e-5 --out " +
                             out.string() + " --quiet --time 0.01");
  std::printf("%s", r.output.c_str());
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("--set: 'gas.time_step': the gas step DT = 2.5e-05 s exceeds the stability limit"),
            std::string::npos);
  EXPECT_NE(r.output.find("(allowed: <= "), std::string::npos);
  EXPECT_FALSE(fs::exists(out / "stats.csv"));
  // the automatic DT runs, with a notice
  const Result a = runBinary("run " + scene.string() + " --set gas.pressure=1013 --out " + out.string() + " --quiet --time 0.005");
  std::printf("%s", a.output.c_str());
  EXPECT_EQ(a.exitCode, 0);
  EXPECT_NE(a.output.find("notice: gas.time_step: automatic DT shortened"), std::string::npos);
  EXPECT_FALSE(hasNonFinite(readFile(out / "stats.csv")));
  EXPECT_FALSE(hasNonFinite(readFile(out / "summary.json")));
}

// a negative --time (the option's "not given" value inside) is refused with a readable message, not
// read as the scene's own time
TEST(HeadlessRunGuard, NegativeTimeIsRefused) {
  const fs::path scene = writeScene("negative_time.toml", kHard);
  const fs::path out = kDir / "negative_time";
  fs::remove_all(out);
  for (const std::string command : {"run ", "sweep "}) {
    const Result r = runBinary(command + scene.string() + (command == "sweep " ? " --vary frequency=50" : " --quiet") +
                               " --time -1 --out " + out.string());
    std::printf("%s: exit %d, %s", command.c_str(), r.exitCode, r.output.c_str());
    EXPECT_EQ(r.exitCode, 64);  // a usage error (app/main.cpp)
    EXPECT_NE(r.output.find("--time: must be 0 or more, got -1"), std::string::npos);
    EXPECT_FALSE(fs::exists(out));
  }
}

// options that do not go together, or a malformed --vary, are usage errors too (app/usage_error.h):
// exit code 64, the option named, no run started
TEST(HeadlessRunGuard, OptionsThatDoNotGoTogetherAreUsageErrors) {
  const fs::path scene = writeScene("usage.toml", kHard);
  const fs::path out = kDir / "usage";
  fs::remove_all(out);
  const struct {
    std::string args, message;
  } cases[] = {
      {"run " + scene.string() + " --quiet --time 0.002 --movie m.mp4", "--movie m.mp4 needs frames"},
      {"run " + scene.string() + " --quiet --time 0.002 --piv --checkpoint-every 0.001", "--piv cannot be combined"},
      {"sweep " + scene.string() + " --vary frequency=fifty --time 0.002", "--vary frequency=fifty: 'fifty' is not a number"},
      {"sweep " + scene.string() + " --vary gamma=9:1:1 --time 0.002", "needs a <= b and step > 0"},
      {"sweep " + scene.string() + " --vary gamma=2,3 --time 0.002 --point 5", "--point 5: the grid has 2 points"},
  };
  for (const auto& c : cases) {
    fs::remove_all(out);
    const Result r = runBinary(c.args + " --out " + out.string());
    std::printf("%s: exit %d, %s", c.args.substr(0, 5).c_str(), r.exitCode, r.output.c_str());
    EXPECT_EQ(r.exitCode, 64) << c.args;
    EXPECT_NE(r.output.find("vibrobed: usage: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out / "stats.csv"));
    EXPECT_FALSE(fs::exists(out / "point_0"));
    EXPECT_EQ(r.output.find("particles, dt ="), std::string::npos) << "the scene was compiled first";
  }
}

// the GUI session (app/gui_session.cpp): a refused slider change is shown, not thrown, and the
// model keeps stepping with its old values; an accepted one shows the guard's notice
TEST(GuiSessionGuard, RefusedChangeIsShownAndTheRunGoesOn) {
  const fs::path scene = writeScene("gui.toml", std::string(kHard) + "[check]\nmax_overlap = 0.5\n");
  vibrobed::app::GuiSession s;
  s.threads = 1;
  s.load(scene.string(), {"gas.time_step=2.5e-5"});
  EXPECT_NE(s.controlNotice.find("expected overlap"), std::string::npos) << s.controlNotice;
  s.pending.gasPressure = 1013;
  s.pendingChanged = true;
  s.applyPending();
  std::printf("refused: %s\n", s.controlError.c_str());
  EXPECT_NE(s.controlError.find("'gas.pressure'"), std::string::npos);
  EXPECT_NE(s.controlError.find("allowed: >= "), std::string::npos);
  EXPECT_EQ(s.model.gas.initialPressure, 101325);
  EXPECT_EQ(s.pending.gasPressure, 101325);
  s.playing = false;
  s.singleSteps = 3;
  s.advance();
  EXPECT_TRUE(s.banner.empty()) << s.banner;
  EXPECT_GT(s.state.time, 0);
  s.pending.gasPressure = 2e5;
  s.pendingChanged = true;
  s.applyPending();
  EXPECT_TRUE(s.controlError.empty()) << s.controlError;
  EXPECT_EQ(s.model.gas.initialPressure, 2e5);
}

}  // namespace
