// Tests app/sweep.cpp and app/sweep_grid.cpp: grid expansion and overrides, a 4-point sweep
// through the built binary (results.csv, phase_diagram.png), --point / --collect, and a sweep
// killed mid-way that a rerun completes without redoing finished points; with --checkpoint-every,
// a stopped point that resumes, a later --time that runs finished points on, and --reanalyse.
#include "app/sweep_grid.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "render/image_io.h"

namespace vibrobed::app {
namespace {

namespace fs = std::filesystem;

const fs::path kDir = fs::temp_directory_path() / ("vibrobed_sweep_test_" + std::to_string(::getpid()));

struct Result {
  int exitCode;
  std::string output;
};

Result runBinary(const std::string& args) {
  fs::create_directories(kDir);
  const std::string log = (kDir / "command.log").string();
  const int status = std::system((std::string(VIBROBED_BINARY) + " " + args + " > " + log + " 2>&1").c_str());
  return {WEXITSTATUS(status), readTextFile(log)};
}

fs::path writeScene(const std::string& name, const std::string& text) {
  fs::create_directories(kDir);
  std::ofstream(kDir / name) << text;
  return kDir / name;
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// Starts `vibrobed ARGS` (a sweep writing into OUT), and once point 0 has written its first
// checkpoint, stops it: with SIGTERM to the sweep alone (kill PID, Slurm's scancel of a job
// step), or with SIGINT to the sweep's whole process group as a terminal's Ctrl-C does. Returns
// the sweep's exit code and output.
Result stopSweepDuringPoint0(const std::string& args, const fs::path& out, bool ctrlC) {
  fs::create_directories(kDir);
  const fs::path log = kDir / "stopped.log";
  const pid_t pid = fork();
  if (pid < 0) return {-1, "fork failed"};
  if (pid == 0) {
    if (ctrlC) setpgid(0, 0);  // a group of its own, like a shell's foreground job
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
    std::vector<std::string> words = {"vibrobed"};
    std::istringstream in(args);
    for (std::string w; in >> w;) words.push_back(w);
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    execv(VIBROBED_BINARY, argv.data());
    _exit(127);
  }
  if (ctrlC) setpgid(pid, pid);  // either side may get there first
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(out / "point_0" / "checkpoint.bin") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  if (ctrlC) kill(-pid, SIGINT);  // the sweep and its running point both get it
  else kill(pid, SIGTERM);        // the sweep passes it on to its running point
  int status = 0;
  waitpid(pid, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), readTextFile(log.string())};
}

// 200 particles, a few ms: each point runs in well under a second
const char* kTiny = R"(
[scene]
name = "sweep-tiny"
[box]
size = [0.88e-3, 0.44e-3, 3e-3]
[[species]]
name = "bronze"
density = 8900
radius = 55e-6
count = 50
[[species]]
name = "glass"
density = 2525
radius = 55e-6
count = 150
[vibration]
frequency = 50
amplitude = 0.2e-3
[time]
end = 0.01
[output]
interval = 0.005
)";

TEST(SweepGrid, RangesListsAndOrder) {
  const SweepAxis f = parseVaryOption("frequency=25:200:25");
  EXPECT_EQ(f.key, "vibration.frequency");
  ASSERT_EQ(f.values.size(), 8u);
  EXPECT_EQ(f.values.front(), "25");
  EXPECT_EQ(f.values.back(), "200");
  const SweepAxis g = parseVaryOption("gamma=0.1:0.3:0.1");  // no rounding loss of the end point
  ASSERT_EQ(g.values.size(), 3u);
  EXPECT_EQ(g.values[2], "0.3");
  const SweepAxis mu = parseVaryOption("contact.friction=0,0.1,0.5");
  EXPECT_EQ(mu.key, "contact.friction");
  EXPECT_EQ(mu.values.size(), 3u);
  EXPECT_EQ(parseVaryOption("pressure=1e5,1e7").key, "gas.pressure");
  EXPECT_THROW(parseVaryOption("frequency"), std::invalid_argument);
  EXPECT_THROW(parseVaryOption("frequency=1:2"), std::invalid_argument);
  EXPECT_THROW(parseVaryOption("frequency=5:1:1"), std::invalid_argument);
  EXPECT_THROW(parseVaryOption("frequency=1:x:1"), std::invalid_argument);
  EXPECT_THROW(parseVaryOption("speed=1,2"), std::invalid_argument);  // neither known nor dotted
  EXPECT_THROW(parseVaryOption("frequency=50,abc"), std::invalid_argument);  // a named axis takes numbers only
  EXPECT_EQ(parseVaryOption("gas.boundary.top=\"wall\",\"pressure\"").values.size(), 2u);  // a scene key: any TOML value

  const std::vector<SweepPoint> grid = expandGrid({parseVaryOption("frequency=25,50"), parseVaryOption("gamma=6:10:2")});
  ASSERT_EQ(grid.size(), 6u);
  EXPECT_EQ(grid[1].values, (std::vector<std::string>{"25", "8"}));  // the first axis varies slowest
  EXPECT_EQ(grid[5].values, (std::vector<std::string>{"50", "10"}));
  EXPECT_EQ(grid[5].index, 5);
}

TEST(SweepGrid, GammaBecomesAmplitudeWhenTheSceneGivesAmplitude) {
  const fs::path scene = writeScene("grid.toml", kTiny);
  const std::vector<SweepAxis> axes = {parseVaryOption("frequency=50"), parseVaryOption("gamma=10")};
  const SceneVibration v = readSceneVibration(scene.string(), {});
  EXPECT_TRUE(v.hasAmplitude);
  EXPECT_FALSE(v.hasGamma);
  const std::vector<std::string> sets = pointOverrides(axes, expandGrid(axes)[0], v, {"contact.friction=0.2"});
  ASSERT_EQ(sets.size(), 3u);
  EXPECT_EQ(sets[0], "contact.friction=0.2");
  EXPECT_EQ(sets[1], "vibration.frequency=50");
  const double a = std::stod(sets[2].substr(sets[2].find('=') + 1));
  EXPECT_EQ(sets[2].substr(0, sets[2].find('=')), "vibration.amplitude");
  EXPECT_NEAR(a, 10 * 9.81 / std::pow(2 * M_PI * 50, 2), 1e-12);
  // a scene that gives Gamma keeps it
  SceneVibration g = v;
  g.hasAmplitude = false, g.hasGamma = true;
  EXPECT_EQ(pointOverrides(axes, expandGrid(axes)[0], g, {})[1], "vibration.gamma=10");
}

TEST(SweepGrid, JsonValues) {
  const std::string j = "{\n  \"status\": \"completed\",\n  \"final_h_rel\": -1.5e-05,\n  \"n\": 3\n}\n";
  EXPECT_EQ(jsonValue(j, "status"), "completed");
  EXPECT_EQ(jsonValue(j, "final_h_rel"), "-1.5e-05");
  EXPECT_EQ(jsonValue(j, "n"), "3");
  EXPECT_FALSE(jsonValue(j, "missing"));
}

TEST(Sweep, FourPointsMakeResultsAndDiagram) {
  const fs::path scene = writeScene("tiny.toml", kTiny);
  const fs::path out = kDir / "four";
  fs::remove_all(out);
  const Result r = runBinary("sweep " + scene.string() + " --vary frequency=40:60:20 --vary gamma=2,3 --time 0.01 --jobs 2 --out " + out.string());
  std::printf("%s", r.output.c_str());
  ASSERT_EQ(r.exitCode, 0);
  const std::string csv = readTextFile((out / "results.csv").string());
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "point,frequency,gamma,classification,final_h_rel,segregation_intensity,"
                                           "convection_strength,convection_strength_error,field_rms,field_rms_error,z_c,status,wall_time");
  EXPECT_EQ(lines(csv), 5);
  EXPECT_NE(csv.find("\n3,60,3,"), std::string::npos);
  EXPECT_EQ(csv.find("failed"), std::string::npos);
  const std::string point = readTextFile((out / "point_3" / "point.json").string());
  EXPECT_EQ(jsonValue(point, "frequency"), "60");
  EXPECT_EQ(jsonValue(point, "gamma"), "3");
  const std::string summary = readTextFile((out / "point_3" / "summary.json").string());
  EXPECT_NEAR(std::stod(jsonValue(summary, "gamma").value()), 3.0, 1e-9);  // Gamma reached the run as A
  EXPECT_TRUE(jsonValue(summary, "classification"));
  // the row carries what the run measured: its classification, h_rel and segregation intensity,
  // and no convection or impact figures, which this scene does not analyse
  const size_t row = csv.find("\n3,60,3,") + 1;
  EXPECT_EQ(csv.substr(row, csv.find('\n', row) - row),
            "3,60,3," + jsonValue(summary, "classification").value() + "," + jsonValue(summary, "final_h_rel").value() +
                "," + jsonValue(summary, "segregation_intensity").value() + ",,,,,,completed," +
                jsonValue(summary, "wall_time").value());
  const sim::GreyImage png = render::readGreyImage((out / "phase_diagram.png").string());
  EXPECT_EQ(png.width, 800);
  EXPECT_EQ(png.height, 480);
}

TEST(Sweep, PointByPointThenCollect) {
  const fs::path scene = writeScene("tiny.toml", kTiny);
  const fs::path out = kDir / "array";
  fs::remove_all(out);
  const std::string args = "sweep " + scene.string() + " --vary gamma=2,3 --time 0.005 --out " + out.string();
  for (int k : {1, 0}) EXPECT_EQ(runBinary(args + " --point " + std::to_string(k)).exitCode, 0);
  EXPECT_FALSE(fs::exists(out / "results.csv"));  // array tasks leave the table to --collect
  const Result again = runBinary(args + " --point 1");
  EXPECT_NE(again.output.find("already done"), std::string::npos);
  const Result bad = runBinary(args + " --point 2");
  EXPECT_EQ(bad.exitCode, 64);  // a usage error (app/usage_error.h)
  EXPECT_NE(bad.output.find("the grid has 2 points"), std::string::npos);
  const Result c = runBinary(args + " --collect");
  std::printf("%s", c.output.c_str());
  EXPECT_EQ(c.exitCode, 0);
  const std::string csv = readTextFile((out / "results.csv").string());
  EXPECT_EQ(lines(csv), 3);
  EXPECT_NE(csv.find("\n1,3,"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "phase_diagram.png"));
  // a changed grid marks old folders stale instead of reusing them
  const Result other = runBinary("sweep " + scene.string() + " --vary gamma=4,5 --time 0.005 --out " + out.string() + " --collect");
  EXPECT_NE(other.exitCode, 0);
  EXPECT_NE(readTextFile((out / "results.csv").string()).find("stale"), std::string::npos);
}

// a value out of range at the last point stops the sweep before its first point runs (every
// point's scene is checked up front, app/sweep.cpp), for the whole grid and for --point K alike
TEST(Sweep, SceneErrorAtAnyPointStopsTheSweepBeforeItStarts) {
  const fs::path scene = writeScene("tiny.toml", kTiny);
  const fs::path out = kDir / "bad";
  for (const std::string extra : {"", " --point 0"}) {
    fs::remove_all(out);
    const Result r =
        runBinary("sweep " + scene.string() + " --vary contact.restitution_normal=0.9,0.8,2 --out " + out.string() + extra);
    std::printf("sweep%s: exit %d\n%s", extra.c_str(), r.exitCode, r.output.c_str());
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.output.find("point 2/3 (contact.restitution_normal=2) has a scene error; no point started"), std::string::npos);
    EXPECT_NE(r.output.find("contact.restitution_normal"), std::string::npos);
    EXPECT_FALSE(fs::exists(out / "point_0"));
  }
}

// a point whose values are each in range but do not fit together (the plate stroke of Gamma = 40
// at 40 Hz, 2A = 12 mm, under the 3 mm lid) is refused by the stability guard: an outcome of that
// point, shown in results.csv and the diagram, and the sweep goes on; a rerun counts it as done
TEST(Sweep, PointRefusedByTheGuardIsRecordedAndTheSweepGoesOn) {
  const fs::path scene = writeScene("tiny.toml", kTiny);
  const fs::path out = kDir / "refused";
  fs::remove_all(out);
  const std::string command = "sweep " + scene.string() + " --vary frequency=40 --vary gamma=2,40,3 --time 0.01 --jobs 1 --out " + out.string();
  const Result r = runBinary(command);
  std::printf("%s", r.output.c_str());
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.output.find("point 1/3 (frequency=40 gamma=40): refused: --set: 'vibration.amplitude': the plate stroke"),
            std::string::npos);
  EXPECT_EQ(r.output.find("no more points started"), std::string::npos);
  const std::string csv = readTextFile((out / "results.csv").string());
  EXPECT_NE(csv.find("\n0,40,2,"), std::string::npos);
  EXPECT_NE(csv.find("\n1,40,40,,,,,,,,,refused,\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n2,40,3,"), std::string::npos);
  EXPECT_EQ(lines(csv), 4);
  EXPECT_EQ(jsonValue(readTextFile((out / "point_1" / "refused.json").string()), "refused_key"), "vibration.amplitude");
  EXPECT_FALSE(fs::exists(out / "point_0" / "refused.json"));
  const Result again = runBinary(command);
  EXPECT_EQ(again.exitCode, 0);
  EXPECT_NE(again.output.find("3 points, 3 done, 0 to run"), std::string::npos) << again.output;
}

// a point that goes unstable (here: any overlap above 1e-4 d stops it) is an outcome too; its
// sweep line names the check that stopped it and when, and the diagram draws it as unstable
TEST(Sweep, UnstablePointIsReportedWithItsCheck) {
  const fs::path scene = writeScene("tiny.toml", kTiny);
  const fs::path out = kDir / "unstable";
  fs::remove_all(out);
  const Result r = runBinary("sweep " + scene.string() + " --vary check.max_overlap=0.3,1e-4 --time 0.01 --jobs 1 --out " +
                             out.string());
  std::printf("%s", r.output.c_str());
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.output.find("point 1/2 (check.max_overlap=1e-4): unstable (instability: check 'overlap' failed at t = "),
            std::string::npos);
  const std::string csv = readTextFile((out / "results.csv").string());
  EXPECT_NE(csv.find(",completed,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",unstable,"), std::string::npos) << csv;
}

TEST(Sweep, KilledSweepResumesWithoutRedoingFinishedPoints) {
  const fs::path scene = writeScene("tiny.toml", kTiny);
  const fs::path out = kDir / "killed";
  fs::remove_all(out);
  const std::string grid = "--vary frequency=40,50 --vary gamma=2,3 --time 0.04 --jobs 1 --out " + out.string();
  // the whole sweep (parent and running child) dies at once, as on a lost node
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    setpgid(0, 0);
    const std::string cmd = std::string(VIBROBED_BINARY) + " sweep " + scene.string() + " " + grid + " > " +
                            (kDir / "killed.log").string() + " 2>&1";
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  setpgid(pid, pid);
  auto completed = [&](int k) { return fs::exists(out / ("point_" + std::to_string(k)) / "summary.json"); };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (!(completed(0) && completed(1)) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(-pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_TRUE(completed(0) && completed(1)) << readTextFile((kDir / "killed.log").string());
  int finished = 0;
  std::vector<fs::file_time_type> before;
  for (int k = 0; k < 4; ++k) {
    finished += completed(k);
    before.push_back(completed(k) ? fs::last_write_time(out / ("point_" + std::to_string(k)) / "summary.json")
                                  : fs::file_time_type{});
  }
  ASSERT_LT(finished, 4) << "the sweep finished before it could be killed";
  EXPECT_FALSE(fs::exists(out / "results.csv"));

  const Result r = runBinary("sweep " + scene.string() + " " + grid);
  std::printf("%s", r.output.c_str());
  ASSERT_EQ(r.exitCode, 0);
  EXPECT_NE(r.output.find(std::to_string(finished) + " done, " + std::to_string(4 - finished) + " to run"),
            std::string::npos);
  for (int k = 0; k < 4; ++k) {
    const fs::path summary = out / ("point_" + std::to_string(k)) / "summary.json";
    ASSERT_TRUE(fs::exists(summary));
    if (before[k] != fs::file_time_type{}) {
      EXPECT_EQ(fs::last_write_time(summary), before[k]) << "point " << k << " redone";
    }
  }
  const std::string csv = readTextFile((out / "results.csv").string());
  EXPECT_EQ(lines(csv), 5);
  EXPECT_EQ(csv.find("failed"), std::string::npos);
  // nothing left to do: a third run runs nothing
  EXPECT_NE(runBinary("sweep " + scene.string() + " " + grid).output.find("4 done, 0 to run"), std::string::npos);
}

// With --checkpoint-every a stopped sweep's running point goes on from the checkpoint it wrote on
// SIGTERM, as the sweep never stopped; a later --time runs the finished points on from their end
// checkpoints; --reanalyse writes their analyses again without stepping.
TEST(Sweep, CheckpointedPointsResumeRunOnAndReanalyse) {
  const fs::path scene = writeScene("tiny.toml", kTiny);
  const fs::path out = kDir / "checkpointed", reference = kDir / "uncheckpointed";
  fs::remove_all(out);
  fs::remove_all(reference);
  const std::string grid = "--vary gamma=2,3 --jobs 1 --checkpoint-every 0.05 --out " + out.string();
  const Result stoppedRun = stopSweepDuringPoint0("sweep " + scene.string() + " --time 0.3 " + grid, out, false);
  std::printf("%s", stoppedRun.output.c_str());
  EXPECT_EQ(stoppedRun.exitCode, 130);
  const std::string stopped = readTextFile((out / "point_0" / "summary.json").string());
  ASSERT_EQ(jsonValue(stopped, "status"), "interrupted") << "point 0 ended before the stop";
  std::printf("point 0 stopped at t = %s s\n", jsonValue(stopped, "simulated_time").value_or("?").c_str());

  const Result resumed = runBinary("sweep " + scene.string() + " --time 0.3 " + grid);
  std::printf("%s", resumed.output.c_str());
  ASSERT_EQ(resumed.exitCode, 0);
  EXPECT_NE(resumed.output.find("2 to run (1 from their checkpoints)"), std::string::npos);
  EXPECT_NE(resumed.output.find("point 0 resumes from its checkpoint"), std::string::npos);
  ASSERT_EQ(runBinary("sweep " + scene.string() + " --time 0.3 --vary gamma=2,3 --out " + reference.string()).exitCode, 0);
  for (const char* file : {"stats.csv", "profile.csv", "cycle.csv"})
    EXPECT_EQ(readTextFile((out / "point_0" / file).string()), readTextFile((reference / "point_0" / file).string()))
        << file << " of the resumed point differs from the point run in one go";
  const std::string summary0 = readTextFile((out / "point_0" / "summary.json").string());
  EXPECT_EQ(jsonValue(summary0, "resumed_from"), jsonValue(stopped, "simulated_time"));
  EXPECT_EQ(jsonValue(summary0, "final_h_rel"),
            jsonValue(readTextFile((reference / "point_0" / "summary.json").string()), "final_h_rel"));

  // a later --time: both points run on from their end checkpoints
  const Result longer = runBinary("sweep " + scene.string() + " --time 0.35 " + grid);
  std::printf("%s", longer.output.c_str());
  ASSERT_EQ(longer.exitCode, 0);
  EXPECT_NE(longer.output.find("0 done, 2 to run (2 from their checkpoints)"), std::string::npos);
  for (int k = 0; k < 2; ++k) {
    const std::string s = readTextFile((out / ("point_" + std::to_string(k)) / "summary.json").string());
    EXPECT_NEAR(std::stod(jsonValue(s, "resumed_from").value_or("0")), 0.3, 1e-4) << "point " << k;
    EXPECT_NEAR(std::stod(jsonValue(s, "simulated_time").value_or("0")), 0.35, 1e-4) << "point " << k;
  }
  EXPECT_EQ(lines(readTextFile((out / "results.csv").string())), 3);
  // killed between its end checkpoint and its summary: the point is finished from the checkpoint
  const std::string ended = readTextFile((out / "point_0" / "summary.json").string());
  fs::remove(out / "point_0" / "summary.json");
  const Result finished = runBinary("sweep " + scene.string() + " --time 0.35 " + grid);
  ASSERT_EQ(finished.exitCode, 0);
  EXPECT_NE(finished.output.find("point 0 has a checkpoint at its end time but no summary"), std::string::npos);
  const std::string rewritten = readTextFile((out / "point_0" / "summary.json").string());
  EXPECT_EQ(jsonValue(rewritten, "status"), "completed");
  EXPECT_EQ(jsonValue(rewritten, "segregation_intensity"), jsonValue(ended, "segregation_intensity"));

  // --reanalyse: a lost analysis file and summary figure come back as they were, the point's
  // status and timings are its run's
  const fs::path p1 = out / "point_1";
  const std::string profile = readTextFile((p1 / "profile.csv").string()), before = readTextFile((p1 / "summary.json").string());
  fs::remove(p1 / "profile.csv");
  std::string stripped = before;
  stripped.erase(stripped.find("\"segregation_intensity\""), stripped.find('\n', stripped.find("\"segregation_intensity\"")) -
                                                                 stripped.find("\"segregation_intensity\"") + 1);
  std::ofstream(p1 / "summary.json") << stripped;
  const Result again = runBinary("sweep " + scene.string() + " --time 0.35 " + grid + " --reanalyse");
  std::printf("%s", again.output.c_str());
  ASSERT_EQ(again.exitCode, 0);
  EXPECT_NE(again.output.find("reanalysing 2 points"), std::string::npos);
  EXPECT_EQ(readTextFile((p1 / "profile.csv").string()), profile);
  const std::string after = readTextFile((p1 / "summary.json").string());
  for (const char* key : {"segregation_intensity", "classification", "wall_time", "resumed_from", "status"})
    EXPECT_EQ(jsonValue(after, key), jsonValue(before, key)) << key;
  EXPECT_TRUE(jsonValue(after, "reanalysed_by"));
  // a shorter --time than the checkpoints' starts the points over
  const Result shorter = runBinary("sweep " + scene.string() + " --time 0.1 " + grid);
  EXPECT_EQ(shorter.exitCode, 0);
  EXPECT_NE(shorter.output.find("is past the end time"), std::string::npos);
  EXPECT_NE(shorter.output.find("(0 from their checkpoints)"), std::string::npos);
}

// Ctrl-C on a terminal signals the sweep and its points at once. The sweep's own request to stop
// must not count as the second signal that makes a point end at once: each point stops at the
// step it was in, with its checkpoint there, and a rerun resumes it from that time.
TEST(Sweep, CtrlCStopsEachPointOnceAtItsCheckpoint) {
  const fs::path scene = writeScene("tiny.toml", kTiny);
  const fs::path out = kDir / "ctrl_c";
  fs::remove_all(out);
  const std::string command = "sweep " + scene.string() + " --time 0.3 --vary gamma=2,3 --jobs 2 --checkpoint-every 0.05 --out " + out.string();
  const Result stopped = stopSweepDuringPoint0(command, out, true);
  std::printf("%s", stopped.output.c_str());
  EXPECT_EQ(stopped.exitCode, 130);
  std::vector<std::string> stopTimes;
  for (int k = 0; k < 2; ++k) {
    const std::string s = readTextFile((out / ("point_" + std::to_string(k)) / "summary.json").string());
    std::printf("point %d: status %s, t = %s s, %s\n", k, jsonValue(s, "status").value_or("none (no summary)").c_str(),
                jsonValue(s, "simulated_time").value_or("?").c_str(), jsonValue(s, "diagnosis").value_or("").c_str());
    EXPECT_EQ(jsonValue(s, "status"), "interrupted") << "point " << k << " was ended at once, without its summary";
    stopTimes.push_back(jsonValue(s, "simulated_time").value_or("none"));
  }
  const Result resumed = runBinary(command);
  std::printf("%s", resumed.output.c_str());
  ASSERT_EQ(resumed.exitCode, 0);
  EXPECT_NE(resumed.output.find("2 to run (2 from their checkpoints)"), std::string::npos);
  for (int k = 0; k < 2; ++k)
    EXPECT_EQ(jsonValue(readTextFile((out / ("point_" + std::to_string(k)) / "summary.json").string()), "resumed_from"), stopTimes[k])
        << "point " << k << " did not resume from where it stopped";
}

}  // namespace
}  // namespace vibrobed::app
