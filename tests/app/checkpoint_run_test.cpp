// `vibrobed run --checkpoint-every S` / `--resume` through the built binary: a run split in two (and
// one stopped by SIGTERM) writes the same stats.csv and cycle.csv as the run that never stopped;
// missing, truncated, corrupt and other-scene checkpoints are refused with a clear error, while a
// comment added to the scene file does not stop a resume; a stats.csv from an earlier build gets
// the columns added since; `--reanalyse` rewrites the analyses of a finished run from its checkpoint.
#include <gtest/gtest.h>

#include "support/beds.h"
#include "support/run_binary.h"
#include "support/temp_folders.h"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

using Result = vibrobed::test::RunResult;
using vibrobed::test::readFile;

Result runBinary(const std::string& args) { return vibrobed::test::runBinary(args, "checkpoint_test"); }

// one folder per process: ctest runs the tests of this file as parallel processes
const std::string kFolder = "vibrobed_checkpoint_test_" + std::to_string(::getpid());
const fs::path kDir = fs::temp_directory_path() / kFolder;

// a frictional bronze/glass bed in air (2-D gas), settled first: the checkpoint carries gas,
// tangential springs and the cycle averages
const std::string kBed = vibrobed::test::frictionalBedInAir("ckpt", "0.01") + "[output]\ninterval = 0.002\n";

fs::path sceneFile() {
  static const bool removedAtExit = (vibrobed::test::tempFolders().paths.push_back(kDir), true);
  (void)removedAtExit;
  return vibrobed::test::writeScene(kFolder, "ckpt.toml", kBed);
}

std::string runArgs(const fs::path& out) { return "run " + sceneFile().string() + " --quiet --out " + out.string(); }

int countRows(const std::string& csv) {
  int n = 0;
  for (char c : csv) n += c == '\n';
  return n - 1;
}

// the never-stopped run, once per test binary
const fs::path& plainRun() {
  static const fs::path out = [] {
    const fs::path o = kDir / "plain";
    fs::remove_all(o);
    const Result r = runBinary(runArgs(o) + " --threads 1");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    return o;
  }();
  return out;
}

void expectSameOutputs(const fs::path& resumed) {
  for (const char* f : {"stats.csv", "cycle.csv"}) {
    const std::string a = readFile(plainRun() / f), b = readFile(resumed / f);
    std::printf("%s: %d rows never stopped, %d rows resumed, %s\n", f, countRows(a), countRows(b),
                a == b ? "identical" : "DIFFERENT");
    EXPECT_FALSE(a.empty());
    EXPECT_EQ(a, b) << f;
  }
}

}  // namespace

TEST(CheckpointRun, SplitRunMatchesTheRunThatNeverStopped) {
  const fs::path out = kDir / "split";
  fs::remove_all(out);
  // first segment on 2 threads, with checkpoints during settling (t < 0) and the run
  Result r = runBinary(runArgs(out) + " --threads 2 --time 0.013 --checkpoint-every 0.004");
  std::printf("%s", r.output.c_str());
  ASSERT_EQ(r.exitCode, 0);
  EXPECT_TRUE(fs::exists(out / "checkpoint.bin"));
  // t = -0.008, -0.004, 0, 0.004, 0.008, 0.012 and the end
  EXPECT_NE(readFile(out / "summary.json").find("\"checkpoints_written\": 7"), std::string::npos)
      << readFile(out / "summary.json");
  std::printf("checkpoint: %.1f kB\n", fs::file_size(out / "checkpoint.bin") / 1e3);
  // second segment on 1 thread, on to the scene's end
  r = runBinary(runArgs(out) + " --threads 1 --resume");
  std::printf("%s", r.output.c_str());
  ASSERT_EQ(r.exitCode, 0);
  EXPECT_NE(r.output.find("resuming from"), std::string::npos);
  const std::string json = readFile(out / "summary.json");
  EXPECT_NE(json.find("\"resumed_from\": 0.013"), std::string::npos) << json;
  EXPECT_NE(json.find("\"status\": \"completed\""), std::string::npos);
  expectSameOutputs(out);
  // the end time was reached: resuming again has nothing to do
  r = runBinary(runArgs(out) + " --resume");
  std::printf("%s", r.output.c_str());
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("end time"), std::string::npos);
}

// A run begun by an earlier build whose stats.csv lacked columns (here the granular temperatures,
// added in session 15) resumes: the columns are added, empty in the rows before the checkpoint,
// and everything else matches the run that never stopped. A file with a column this build does
// not write is refused with the column named.
TEST(CheckpointRun, StatsFromAnEarlierBuildGetTheNewColumnsEmpty) {
  const fs::path out = kDir / "older";
  fs::remove_all(out);
  Result r = runBinary(runArgs(out) + " --threads 1 --time 0.013 --checkpoint-every 0.004");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    size_t start = 0;
    for (size_t at; (at = line.find(',', start)) != std::string::npos; start = at + 1) cells.push_back(line.substr(start, at - start));
    cells.push_back(line.substr(start));
    return cells;
  };
  auto rows = [&split](const std::string& csv) {
    std::vector<std::vector<std::string>> t;
    size_t start = 0;
    for (size_t at; (at = csv.find('\n', start)) != std::string::npos; start = at + 1) t.push_back(split(csv.substr(start, at - start)));
    return t;
  };
  auto join = [](const std::vector<std::string>& cells) {
    std::string line;
    for (size_t k = 0; k < cells.size(); ++k) line += (k ? "," : "") + cells[k];
    return line + "\n";
  };
  // the file as the earlier build wrote it: without the granular_temperature_* columns
  const std::vector<std::vector<std::string>> first = rows(readFile(out / "stats.csv"));
  std::vector<bool> dropped;
  for (const std::string& c : first[0]) dropped.push_back(c.rfind("granular_temperature", 0) == 0);
  std::string older;
  for (const auto& row : first) {
    std::vector<std::string> kept;
    for (size_t k = 0; k < row.size(); ++k)
      if (!dropped[k]) kept.push_back(row[k]);
    older += join(kept);
  }
  // the rows the checkpoint keeps: all but the one written at the end of the segment, which the
  // resumed run writes again
  const int before = int(first.size()) - 2, removed = int(std::count(dropped.begin(), dropped.end(), true));
  ASSERT_GE(removed, 3);  // glass, bronze and their ratio
  std::ofstream(out / "stats.csv", std::ios::trunc) << older;

  r = runBinary(runArgs(out) + " --threads 1 --resume");
  std::printf("%s", r.output.c_str());
  ASSERT_EQ(r.exitCode, 0);
  EXPECT_NE(r.output.find("begun by an earlier build"), std::string::npos);
  const std::vector<std::vector<std::string>> plain = rows(readFile(plainRun() / "stats.csv"));
  const std::vector<std::vector<std::string>> resumed = rows(readFile(out / "stats.csv"));
  ASSERT_EQ(resumed.size(), plain.size());
  int empty = 0, same = 0;
  for (size_t i = 0; i < plain.size(); ++i) {
    ASSERT_EQ(resumed[i].size(), plain[i].size()) << "row " << i;
    for (size_t k = 0; k < plain[i].size(); ++k) {
      if (i >= 1 && int(i) <= before && dropped[k]) {
        EXPECT_EQ(resumed[i][k], "") << "row " << i << ", " << plain[0][k];
        ++empty;
      } else {
        EXPECT_EQ(resumed[i][k], plain[i][k]) << "row " << i << ", " << plain[0][k];
        ++same;
      }
    }
  }
  std::printf("%d rows before the checkpoint, %d columns added: %d cells empty, %d as in the run that never stopped\n",
              before, removed, empty, same);
  EXPECT_EQ(empty, before * removed);

  // a column this build does not write
  r = runBinary(runArgs(out) + " --threads 1 --time 0.013 --checkpoint-every 0.004");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  std::string csv = readFile(out / "stats.csv");
  csv.insert(csv.find('\n'), ",made_up_column");
  for (size_t at = csv.find('\n') + 1; (at = csv.find('\n', at)) != std::string::npos; at += 3) csv.insert(at, ",0");
  std::ofstream(out / "stats.csv", std::ios::trunc) << csv;
  r = runBinary(runArgs(out) + " --threads 1 --resume");
  std::printf("extra column: %s", r.output.c_str());
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("made_up_column"), std::string::npos);
}

// The progress line of a resumed run counts only what this process simulated: 0.024 -> 0.03 s is
// 0.006 s over its own wall time (before the fix it divided all 0.03 s by it, five times too fast).
TEST(CheckpointRun, ResumedProgressCountsOnlyThisSegment) {
  const fs::path out = kDir / "progress";
  fs::remove_all(out);
  Result r = runBinary(runArgs(out) + " --threads 1 --time 0.024 --checkpoint-every 1");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  r = runBinary("run " + sceneFile().string() + " --out " + out.string() + " --threads 1 --resume");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const size_t at = r.output.rfind("sim/wall = ");
  ASSERT_NE(at, std::string::npos) << r.output;
  const double shown = std::stod(r.output.substr(at + 11));
  const std::string json = readFile(out / "summary.json");
  const size_t w = json.find("\"wall_time\": ");
  ASSERT_NE(w, std::string::npos) << json;
  const double wall = std::stod(json.substr(w + 13));
  const double expected = (0.03 - 0.024) / wall;
  std::printf("resumed segment: sim/wall shown %.4g, 0.006 s / %.3f s = %.4g\n", shown, wall, expected);
  EXPECT_NEAR(shown / expected, 1.0, 0.02);  // %.3g on the line, and the line's clock read just before the summary's
}

// starts `vibrobed run` on the test bed into OUT (with --checkpoint-every EVERY unless empty), sends
// SIGTERM (or the given signals, one after the other) once the run (t >= 0) has begun and returns
// the wait status
int runAndSigterm(const fs::path& out, const char* every, const std::vector<int>& signals = {SIGTERM}) {
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string scene = sceneFile().string(), outDir = out.string();
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    const std::string log = (out / "first.log").string();
    std::freopen(log.c_str(), "w", stderr);
    std::vector<const char*> argv = {VIBROBED_BINARY, "run", scene.c_str(), "--quiet", "--out", outDir.c_str(), "--threads", "1"};
    if (every) argv.insert(argv.end(), {"--checkpoint-every", every});
    argv.push_back(nullptr);
    execv(VIBROBED_BINARY, const_cast<char* const*>(argv.data()));
    _exit(127);
  }
  const auto start = std::chrono::steady_clock::now();
  while (countRows(readFile(out / "stats.csv")) < 2 && std::chrono::steady_clock::now() - start < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  for (int signal : signals) kill(pid, signal);
  int status = 0;
  waitpid(pid, &status, 0);
  std::printf("%s", readFile(out / "first.log").c_str());
  return status;
}

TEST(CheckpointRun, SigtermWritesACheckpointAndResumeFinishesTheRun) {
  const fs::path out = kDir / "sigterm";
  // the signal lands between checkpoint times (every 1 s)
  const int status = runAndSigterm(out, "1");
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  const std::string json = readFile(out / "summary.json");
  EXPECT_NE(json.find("\"status\": \"interrupted\""), std::string::npos) << json;
  EXPECT_NE(json.find("SIGTERM"), std::string::npos);
  EXPECT_NE(json.find("\"classification\""), std::string::npos);  // the analyses of the run so far
  EXPECT_TRUE(fs::exists(out / "profile.csv"));
  const std::string csv = readFile(out / "stats.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');  // only complete rows
  std::printf("stopped with %d stats rows\n", countRows(csv));
  ASSERT_LT(countRows(csv), countRows(readFile(plainRun() / "stats.csv"))) << "the run ended before the signal";

  const Result r = runBinary(runArgs(out) + " --threads 2 --resume --checkpoint-every 1");
  std::printf("%s", r.output.c_str());
  ASSERT_EQ(r.exitCode, 0);
  expectSameOutputs(out);
}

// SIGUSR1 (what a sweep sends its points) asks for the same stop but is never the second signal
// that ends a run at once, before or after a SIGTERM; the diagnosis names the SIGTERM
TEST(CheckpointRun, Sigusr1AndSigtermStopOnce) {
  for (const std::vector<int>& order : {std::vector<int>{SIGUSR1, SIGTERM}, std::vector<int>{SIGTERM, SIGUSR1}}) {
    const fs::path out = kDir / ("sigusr1_" + std::to_string(order[0]));
    const int status = runAndSigterm(out, "1", order);
    ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << WTERMSIG(status) << " instead of stopping (first " << order[0] << ")";
    EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
    const std::string json = readFile(out / "summary.json");
    EXPECT_NE(json.find("\"status\": \"interrupted\""), std::string::npos) << json;
    EXPECT_NE(json.find("stopped by SIGTERM"), std::string::npos) << json;
  }
  const fs::path out = kDir / "sigusr1_alone";
  const int status = runAndSigterm(out, "1", {SIGUSR1, SIGUSR1});
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGUSR1);
  EXPECT_NE(readFile(out / "summary.json").find("stopped by SIGUSR1"), std::string::npos);
}

// without --checkpoint-every a stopped run still ends with complete files and a summary
TEST(CheckpointRun, SigtermWithoutCheckpointsStopsWithASummary) {
  const fs::path out = kDir / "sigterm_plain";
  const int status = runAndSigterm(out, nullptr);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping";
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  const std::string json = readFile(out / "summary.json");
  EXPECT_NE(json.find("\"status\": \"interrupted\""), std::string::npos) << json;
  EXPECT_NE(json.find("no checkpoint"), std::string::npos) << json;
  EXPECT_NE(json.find("\"classification\""), std::string::npos);
  EXPECT_FALSE(fs::exists(out / "checkpoint.bin"));
  const std::string csv = readFile(out / "stats.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  const int rows = countRows(csv);
  std::printf("stopped with %d stats rows\n", rows);
  EXPECT_LT(rows, countRows(readFile(plainRun() / "stats.csv"))) << "the run ended before the signal";
  // the rows written are those of the run that never stopped
  EXPECT_EQ(readFile(plainRun() / "stats.csv").rfind(csv, 0), 0u);
}

TEST(CheckpointRun, RefusesCheckpointsThatDoNotFit) {
  const fs::path out = kDir / "bad";
  fs::remove_all(out);
  Result r = runBinary(runArgs(out) + " --resume");
  std::printf("missing: %s", r.output.c_str());
  EXPECT_EQ(r.exitCode, 1);  // a file error (README, exit codes)
  EXPECT_NE(r.output.find("no checkpoint"), std::string::npos);

  r = runBinary(runArgs(out) + " --time 0.004 --checkpoint-every 0.002");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const fs::path file = out / "checkpoint.bin";
  const std::string good = readFile(file);
  ASSERT_GT(good.size(), 1000u);

  r = runBinary(runArgs(out) + " --resume --set contact.friction=0.3");
  std::printf("other --set: %s", r.output.c_str());
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("another scene"), std::string::npos);

  // the same scene with a comment and blank lines added (and under another name) resumes: the
  // fingerprint is of the parsed scene, not of the file's text
  const fs::path commented =
      vibrobed::test::writeScene(kFolder, "ckpt_commented.toml", "# the same bed, commented\n\n" + kBed + "\n\n");
  r = runBinary("run " + commented.string() + " --quiet --out " + out.string() + " --resume --time 0.006");
  std::printf("commented scene file: exit %d\n%s", r.exitCode, r.output.c_str());
  EXPECT_EQ(r.exitCode, 0) << r.output;

  std::string bytes = good;
  bytes[bytes.size() / 2] ^= 0x5a;
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
  r = runBinary(runArgs(out) + " --resume");
  std::printf("corrupt: %s", r.output.c_str());
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("checksum mismatch"), std::string::npos);

  std::ofstream(file, std::ios::binary | std::ios::trunc) << good.substr(0, good.size() / 3);
  r = runBinary(runArgs(out) + " --resume");
  std::printf("truncated: %s", r.output.c_str());
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("truncated"), std::string::npos);

  std::ofstream(file, std::ios::binary | std::ios::trunc) << "not a checkpoint at all";
  r = runBinary(runArgs(out) + " --resume");
  std::printf("foreign: %s", r.output.c_str());
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("not a vibrobed checkpoint"), std::string::npos);

  r = runBinary(runArgs(out) + " --checkpoint-every 0.01 --piv");
  std::printf("with --piv: %s", r.output.c_str());
  EXPECT_EQ(r.exitCode, 64);  // options that do not go together: a usage error
  EXPECT_NE(r.output.find("--piv cannot be combined"), std::string::npos);
}

// `--reanalyse` rewrites summary.json and the analysis files from the checkpoint without stepping:
// for a finished run they come out as the run wrote them (plus `reanalysed_by`), the segment's
// figures kept from its summary; stats.csv and the checkpoint are not touched. It refuses to step
// or draw, a run without a checkpoint, and a run that went unstable after its checkpoint.
TEST(CheckpointRun, ReanalyseRewritesTheAnalysesFromTheCheckpoint) {
  const fs::path out = kDir / "reanalyse";
  fs::remove_all(out);
  Result r = runBinary(runArgs(out) + " --threads 1 --checkpoint-every 0.004");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const std::string summary = readFile(out / "summary.json"), stats = readFile(out / "stats.csv"),
                    checkpoint = readFile(out / "checkpoint.bin");
  std::vector<std::pair<std::string, std::string>> analyses;  // the files the analyses write
  for (const char* f : {"profile.csv", "cycle.csv"}) analyses.push_back({f, readFile(out / f)});
  for (const auto& [f, text] : analyses) ASSERT_GT(countRows(text), 0) << f;
  // as if an earlier build had run it: no analysis files, a summary without the classification
  for (const auto& a : analyses) fs::remove(out / a.first);
  const size_t at = summary.find("\n  \"classification\": ");
  ASSERT_NE(at, std::string::npos) << summary;
  std::ofstream(out / "summary.json") << summary.substr(0, at + 1) + summary.substr(summary.find('\n', at + 1) + 1);

  r = runBinary(runArgs(out) + " --threads 2 --reanalyse");
  std::printf("%s", r.output.c_str());
  ASSERT_EQ(r.exitCode, 0);
  std::string again = readFile(out / "summary.json");
  const size_t mark = again.find(",\n  \"reanalysed_by\": ");
  ASSERT_NE(mark, std::string::npos) << again;
  again.erase(mark, again.find('\n', mark + 2) - mark);
  std::printf("summary.json: %zu bytes, %s the run's own without reanalysed_by\n", again.size(),
              again == summary ? "identical to" : "DIFFERENT from");
  EXPECT_EQ(again, summary);
  for (const auto& [f, text] : analyses) {
    std::printf("%s: %d rows, %s\n", f.c_str(), countRows(readFile(out / f)), readFile(out / f) == text ? "identical" : "DIFFERENT");
    EXPECT_EQ(readFile(out / f), text) << f;
  }
  EXPECT_EQ(readFile(out / "stats.csv"), stats);
  EXPECT_EQ(readFile(out / "checkpoint.bin"), checkpoint);

  // without the run's summary the segment's figures are unknown; the status follows the time
  fs::remove(out / "summary.json");
  r = runBinary(runArgs(out) + " --reanalyse");
  EXPECT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("not kept"), std::string::npos) << r.output;
  const std::string bare = readFile(out / "summary.json");
  EXPECT_NE(bare.find("\"status\": \"completed\""), std::string::npos) << bare;
  EXPECT_NE(bare.find("\"classification\": "), std::string::npos) << bare;

  for (const char* extra : {" --resume", " --checkpoint-every 0.01", " --frames 2"}) {
    r = runBinary(runArgs(out) + " --reanalyse" + extra);
    std::printf("--reanalyse%s: %s", extra, r.output.c_str());
    EXPECT_EQ(r.exitCode, 64);
    EXPECT_NE(r.output.find("--reanalyse"), std::string::npos);
  }
  std::ofstream(out / "summary.json") << "{\n  \"status\": \"unstable\",\n  \"simulated_time\": 0.0291\n}\n";
  r = runBinary(runArgs(out) + " --reanalyse");
  std::printf("unstable: %s", r.output.c_str());
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("unstable"), std::string::npos);
  r = runBinary(runArgs(kDir / "reanalyse_none") + " --reanalyse");
  std::printf("no checkpoint: %s", r.output.c_str());
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("no checkpoint"), std::string::npos);
}
