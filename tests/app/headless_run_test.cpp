// `vibrobed run` through the built binary: stats.csv / summary.json contents, --set, scene errors,
// and an unstable run that stops with a diagnosis and complete files.
#include <gtest/gtest.h>

#include "support/run_binary.h"
#include "support/temp_folders.h"

#include "app/run_output.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <omp.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

using Result = vibrobed::test::RunResult;
using vibrobed::test::readFile;

Result runBinary(const std::string& args) { return vibrobed::test::runBinary(args, "run_test"); }

// one folder per process: ctest runs the tests of this file as parallel processes, and two of
// them writing the same scene file at once read it half-written
const std::string kFolder = "vibrobed_run_test_" + std::to_string(::getpid());
const fs::path kDir = fs::temp_directory_path() / kFolder;

fs::path writeScene(const std::string& name, const std::string& text) {
  static const bool removedAtExit = (vibrobed::test::tempFolders().paths.push_back(kDir), true);
  (void)removedAtExit;
  return vibrobed::test::writeScene(kFolder, name, text);
}

const char* kSmall = R"(
[scene]
name = "tiny"
[box]
size = [1.1e-3, 0.65e-3, 4e-3]
[[species]]
name = "bronze"
density = 8900
radius = 55e-6
count = 100
[[species]]
name = "glass"
density = 2525
radius = 55e-6
count = 300
[vibration]
frequency = 55
gamma = 3
[time]
end = 0.01
[output]
interval = 0.002
)";

}  // namespace

TEST(HeadlessRun, WritesStatsAndSummary) {
  const fs::path scene = writeScene("tiny.toml", kSmall);
  const fs::path out = kDir / "out";
  fs::remove_all(out);
  const Result r = runBinary("run " + scene.string() + " --out " + out.string() + " --quiet --set contact.friction=0.2");
  std::printf("%s", r.output.c_str());
  ASSERT_EQ(r.exitCode, 0);
  const std::string csv = readFile(out / "stats.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t,box_z,kinetic_energy,rotational_energy,max_overlap_ratio,mean_height_bronze,mean_height_glass,h_rel,"
            "bed_height,bed_gap,neighbor_rebuilds,granular_temperature_bronze,granular_temperature_glass,"
            "granular_temperature_ratio");
  int rows = 0;
  for (char c : csv) rows += c == '\n';
  EXPECT_EQ(rows - 1, 6);  // t = 0, 0.002, ..., 0.01
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  const std::string json = readFile(out / "summary.json");
  EXPECT_NE(json.find("\"status\": \"completed\""), std::string::npos);
  EXPECT_NE(json.find("\"particle_steps_per_s\""), std::string::npos);
  EXPECT_NE(json.find("\"particles\": 400"), std::string::npos);
}

// Into a file (a CI log, nohup) the progress is whole lines, without the carriage returns that
// rewrite the line in place on a terminal
TEST(HeadlessRun, ProgressIntoAFileIsWholeLines) {
  const fs::path scene = writeScene("tiny.toml", kSmall);
  const fs::path out = kDir / "progress";
  fs::remove_all(out);
  const Result r = runBinary("run " + scene.string() + " --out " + out.string() + " --set packing.settle_time=0.004");
  std::printf("%s", r.output.c_str());
  ASSERT_EQ(r.exitCode, 0);
  EXPECT_EQ(r.output.find('\r'), std::string::npos);
  const size_t line = r.output.find("100.0 %  t = 0.0100 s  sim/wall = ");
  ASSERT_NE(line, std::string::npos);
  EXPECT_NE(r.output.find('\n', line), std::string::npos);
}

// --progress-every sets the interval (0: a line at every step); the settling's lines give the whole
// run's ETA at the settling's pace, so a long settle (S7's 0.2 s) does not leave a CI log without one
TEST(HeadlessRun, ProgressEveryAndTheSettlingsEta) {
  const fs::path scene = writeScene("tiny.toml", kSmall);
  const fs::path out = kDir / "progress_every";
  fs::remove_all(out);
  const Result r = runBinary("run " + scene.string() + " --out " + out.string() +
                             " --threads 1 --time 0.001 --set packing.settle_time=0.002 --progress-every 0");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(r.output.find('\r'), std::string::npos);
  int settling = 0, running = 0;
  double firstEta = -1;
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("settling the bed: t = -") != std::string::npos) {
      const size_t at = line.find("ETA of the run ");
      if (at == std::string::npos) continue;  // the first step: no pace yet
      ++settling;
      if (firstEta < 0) firstEta = std::stod(line.substr(at + 15));
    }
    if (line.find("%  t = 0.0") != std::string::npos && line.find("ETA ") != std::string::npos) ++running;
  }
  std::printf("%d settling lines with an ETA (first %.0f s), %d lines of the run\n", settling, firstEta, running);
  // 0.002 s of settling and 0.001 s of run at dt ~1e-6 s: hundreds of steps each
  EXPECT_GT(settling, 100);
  EXPECT_GT(running, 100);
  EXPECT_GE(firstEta, 0);
  EXPECT_LT(firstEta, 60);  // 0.003 s of a 400-particle bed
}

// More threads than cores is said before stepping, on stderr and in summary.json's notices
TEST(HeadlessRun, MoreThreadsThanCoresIsANotice) {
  const fs::path scene = writeScene("tiny.toml", kSmall);
  const fs::path out = kDir / "threads";
  fs::remove_all(out);
  const int threads = omp_get_num_procs() + 1;
  const Result r = runBinary("run " + scene.string() + " --out " + out.string() + " --quiet --time 0.002 --threads " +
                             std::to_string(threads));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const std::string notice = "--threads " + std::to_string(threads) + " on " + std::to_string(threads - 1) + " cores";
  EXPECT_NE(r.output.find("notice: " + notice), std::string::npos) << r.output;
  EXPECT_NE(readFile(out / "summary.json").find(notice), std::string::npos);
  const Result fits = runBinary("run " + scene.string() + " --out " + out.string() + " --quiet --time 0.002 --threads 1");
  EXPECT_EQ(fits.output.find("notice: --threads"), std::string::npos) << fits.output;
}

// --time reaches the scene as the very number given: std::to_string's six decimals made
// --time 4e-7 an end time of 0 and --time 0.0123456789 one of 0.012346
TEST(HeadlessRun, TimeOptionReachesTheSceneWithAllItsDigits) {
  for (double t : {4e-7, 0.0123456789, 2.0, 16.0 / 3.0, 1e-12}) {
    const std::string set = vibrobed::app::endTimeOverride(t);
    ASSERT_EQ(set.rfind("time.end=", 0), 0u) << set;
    EXPECT_EQ(std::stod(set.substr(9)), t) << set;
    std::printf("--time %.17g -> %s\n", t, set.c_str());
  }
}

TEST(HeadlessRun, SceneErrorNamesKeyAndLine) {
  const fs::path scene = writeScene("bad.toml", std::string(kSmall) + "[contact]\nrestitution_normal = 2\n");
  const Result r = runBinary("run " + scene.string() + " --quiet --out /tmp/vibrobed_bad");
  std::printf("%s", r.output.c_str());
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("bad.toml:24: 'contact.restitution_normal'"), std::string::npos);
  EXPECT_NE(r.output.find("[0, 1]"), std::string::npos);
}

TEST(HeadlessRun, UnstableRunStopsWithDiagnosisAndCompleteFiles) {
  // springs far too soft for the weight: the overlap passes 5 % of d while settling
  const fs::path scene = writeScene("soft.toml", std::string(kSmall) + "[contact]\nnormal_stiffness = 1e-3\n");
  const fs::path out = kDir / "soft";
  fs::remove_all(out);
  const Result r = runBinary("run " + scene.string() + " --out " + out.string() + " --quiet --time 0.5");
  std::printf("%s", r.output.c_str());
  EXPECT_EQ(r.exitCode, 3);
  EXPECT_NE(r.output.find("check 'overlap' failed"), std::string::npos);
  const std::string json = readFile(out / "summary.json");
  EXPECT_NE(json.find("\"status\": \"unstable\""), std::string::npos);
  EXPECT_NE(json.find("\"diagnosis\""), std::string::npos);
  const std::string csv = readFile(out / "stats.csv");
  EXPECT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');  // only complete rows
  EXPECT_EQ(csv.find("nan"), std::string::npos);
}

TEST(HeadlessRun, ScenesAndHelp) {
  const Result scenes = runBinary("scenes");
  EXPECT_EQ(scenes.exitCode, 0);
  EXPECT_NE(scenes.output.find("bronze-glass-vacuum"), std::string::npos);
  const Result help = runBinary("--help");
  EXPECT_EQ(help.exitCode, 0);
  EXPECT_NE(help.output.find("run"), std::string::npos);
  EXPECT_NE(help.output.find("bench"), std::string::npos);
}
