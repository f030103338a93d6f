// `vibrobed sweep SCENE --vary f=a:b:step ...`: runs every grid point headlessly as a child
// `vibrobed run` (up to --jobs at once) into DIR/point_K/, then writes DIR/results.csv and
// DIR/phase_diagram.png (thesis fig. 4.1). Resumable; --point K and --collect split a sweep
// over a cluster scheduler. With --checkpoint-every, points resume from their checkpoints: a broken
// point, or every point when a later --time is asked; --reanalyse rewrites finished points' figures.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fcntl.h>
#include <omp.h>
#include <sys/wait.h>
#include <unistd.h>

#include "app/checkpoint_file.h"
#include "app/commands.h"
#include "app/phase_diagram.h"
#include "app/run_output.h"
#include "app/scene_files.h"
#include "app/sweep_grid.h"
#include "sim/scene/compile_scene.h"

namespace vibrobed::app {

namespace {

namespace fs = std::filesystem;

struct SweepOptions {
  std::string scene;
  std::vector<std::string> vary;  // --vary name=spec
  std::vector<std::string> sets;  // --set key=value for every point
  double time = -1;               // --time [s]
  std::string out;                // --out DIR
  int jobs = 1;                   // --jobs
  int threadsPerJob = 1;          // --threads-per-job
  int point = -1;                 // --point K
  bool collect = false;           // --collect
  double checkpointEvery = 0;     // --checkpoint-every [s]; 0: points keep no checkpoint
  bool reanalyse = false;         // --reanalyse
};

// Everything a point needs, fixed for the whole sweep.
struct Sweep {
  SweepOptions opt;
  std::string scenePath;  // absolute
  std::vector<SweepAxis> axes;
  std::vector<SweepPoint> points;
  SceneVibration vibration;
};

volatile std::sig_atomic_t gStopSignal = 0;
void onStopSignal(int sig) { gStopSignal = sig; }

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ";") + x;
  return s;
}

std::string timeText(double t) {
  if (t < 0) return "scene";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", t);
  return buf;
}

bool isNumber(const std::string& s) {
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return !s.empty() && end && *end == '\0';
}

// The status of a point's latest run: "refused" when the stability guard refused the point's
// values (its run wrote refused.json, app/headless_run.cpp), else its summary's
std::optional<std::string> pointStatus(const std::string& dir) {
  if (fs::exists(dir + "/refused.json")) return "refused";
  return jsonValue(readTextFile(dir + "/summary.json"), "status");
}

// completed, unstable or refused: a deterministic outcome of the point, not a broken run
bool isOutcome(const std::string& status) { return status == "completed" || status == "unstable" || status == "refused"; }

// A point is done when its run has an outcome and point.json names the same scene, time and
// overrides as this sweep.
bool pointIsDone(const Sweep& sw, const SweepPoint& p) {
  const std::string dir = pointDir(sw.opt.out, p.index);
  const std::string point = readTextFile(dir + "/point.json");
  const auto status = pointStatus(dir);
  if (!status || !isOutcome(*status)) return false;
  const std::string time = jsonValue(point, "time").value_or(""), want = timeText(sw.opt.time);
  const bool sameTime = time == want || (isNumber(time) && isNumber(want) && std::stod(time) == std::stod(want));
  return sameTime && jsonValue(point, "overrides") == joined(pointOverrides(sw.axes, p, sw.vibration, sw.opt.sets)) &&
         jsonValue(point, "scene") == sw.scenePath;
}

void writePointJson(const Sweep& sw, const SweepPoint& p, const std::string& dir) {
  JsonObject j;
  j.add("point", p.index);
  j.add("scene", sw.scenePath);
  j.add("time", timeText(sw.opt.time));
  for (size_t a = 0; a < sw.axes.size(); ++a) {
    if (isNumber(p.values[a])) j.addRaw(sw.axes[a].name, p.values[a]);
    else j.add(sw.axes[a].name, p.values[a]);
  }
  j.add("overrides", joined(pointOverrides(sw.axes, p, sw.vibration, sw.opt.sets)));
  j.write(dir + "/point.json");
}

// How a point's run starts: from t = 0; from its checkpoint (--resume); finished from a checkpoint
// at its end time without stepping (--reanalyse: the run was killed between its last checkpoint and
// its summary); or a finished point's figures rewritten by this build (sweep --reanalyse, keeping
// the run's own summary.json for its status and timings).
enum class Start { Fresh, Resume, Finish, Reanalyse };

// How a point that is not done starts: with --checkpoint-every, from point_K/checkpoint.bin when
// it holds this point's scene and overrides (the run's own check) at a time before the end, as a
// killed point's or one of a sweep asked for a later --time; else from t = 0.
Start howToStart(const Sweep& sw, const SweepPoint& p) {
  const std::string path = pointDir(sw.opt.out, p.index) + "/checkpoint.bin";
  if (sw.opt.checkpointEvery <= 0 || !fs::exists(path)) return Start::Fresh;
  const std::vector<std::string> sets = pointOverrides(sw.axes, p, sw.vibration, sw.opt.sets);
  try {
    const double t = runCheckpointTime(readCheckpointFile(path, sceneFingerprint(sw.scenePath, sets), "sweep"));
    std::vector<std::string> timed = sets;  // the end time and step as the run compiles them
    if (sw.opt.time >= 0) timed.push_back(endTimeOverride(sw.opt.time));
    const sim::Compiled compiled = loadAndCompile(sw.scenePath, timed);
    const double end = compiled.model.endTime, halfStep = 0.5 * compiled.model.particleTimeStep;
    if (t < end - halfStep) return Start::Resume;
    if (t < end + halfStep) return Start::Finish;
    std::fprintf(stderr, "sweep: point %d: its checkpoint at t = %.6g s is past the end time %.6g s; it starts over\n",
                 p.index, t, end);
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "sweep: point %d: %s; it starts over\n", p.index, e.what());
  }
  return Start::Fresh;
}

// Starts `vibrobed run` for one point (this very binary); output goes to DIR/point_K/log.txt.
pid_t launchPoint(const Sweep& sw, const SweepPoint& p, Start start) {
  const std::string dir = pointDir(sw.opt.out, p.index);
  fs::create_directories(dir);
  if (start != Start::Reanalyse) {
    fs::remove(dir + "/summary.json");  // a stale summary must not mark a broken rerun as done
    fs::remove(dir + "/refused.json");
    writePointJson(sw, p, dir);
  }
  std::vector<std::string> args = {"vibrobed", "run", sw.scenePath, "--out", dir, "--quiet",
                                   "--threads", std::to_string(sw.opt.threadsPerJob)};
  if (sw.opt.time >= 0) args.insert(args.end(), {"--time", timeText(sw.opt.time)});
  if (start == Start::Resume) args.push_back("--resume");
  if (start == Start::Finish || start == Start::Reanalyse) args.push_back("--reanalyse");
  else if (sw.opt.checkpointEvery > 0) args.insert(args.end(), {"--checkpoint-every", timeText(sw.opt.checkpointEvery)});
  for (const std::string& s : pointOverrides(sw.axes, p, sw.vibration, sw.opt.sets)) args.insert(args.end(), {"--set", s});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log = dir + "/log.txt";
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("sweep: cannot fork");
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
    execv("/proc/self/exe", argv.data());
    _exit(127);
  }
  return pid;
}

std::string describe(const Sweep& sw, const SweepPoint& p) {
  std::string s;
  for (size_t a = 0; a < sw.axes.size(); ++a) s += (a ? " " : "") + sw.axes[a].name + "=" + p.values[a];
  return s;
}

void reportPoint(const Sweep& sw, const SweepPoint& p, double seconds) {
  const std::string dir = pointDir(sw.opt.out, p.index), summary = readTextFile(dir + "/summary.json");
  const std::optional<std::string> status = pointStatus(dir);
  std::string result = status.value_or("failed (see log.txt)");
  if (status == "refused") result += ": " + jsonValue(readTextFile(dir + "/refused.json"), "diagnosis").value_or("");
  if (status == "unstable") {  // which check, and when: the diagnosis up to where it says where
    const std::string d = jsonValue(summary, "diagnosis").value_or("");
    result += " (" + d.substr(0, d.find(", ")) + ")";
  }
  if (const auto c = jsonValue(summary, "classification")) result += " " + *c;
  if (const auto h = jsonValue(summary, "final_h_rel")) result += ", h_rel = " + *h + " m";
  std::fprintf(stderr, "sweep: point %d/%zu (%s): %s, %.1f s\n", p.index, sw.points.size(), describe(sw, p).c_str(),
               result.c_str(), seconds);
}

// A point to run and how it starts
struct Pending {
  int index;
  Start start;
};

// Runs the given points, at most --jobs at once. A scene error (exit code 2: a bad key or value
// in the grid) stops launching more; a point the stability guard refuses (values each in range,
// but the plate stroke does not fit under the lid, say) is an outcome of that point, and the sweep
// goes on. Returns false when stopped by a signal or a scene error.
bool runPoints(const Sweep& sw, const std::vector<Pending>& pending) {
  using Clock = std::chrono::steady_clock;
  struct sigaction act {};
  act.sa_handler = onStopSignal;  // no SA_RESTART: waitpid returns on a signal
  sigaction(SIGINT, &act, nullptr);
  sigaction(SIGTERM, &act, nullptr);
  std::map<pid_t, std::pair<int, Clock::time_point>> running;
  size_t next = 0;
  bool sceneError = false;
  while ((next < pending.size() || !running.empty()) && !gStopSignal) {
    while (next < pending.size() && int(running.size()) < sw.opt.jobs && !gStopSignal && !sceneError) {
      const Pending& k = pending[next++];
      running[launchPoint(sw, sw.points[k.index], k.start)] = {k.index, Clock::now()};
    }
    if (running.empty()) break;  // a scene error stopped the launches
    int status = 0;
    const pid_t done = waitpid(-1, &status, 0);
    if (done < 0 && errno == ECHILD) break;
    if (done <= 0) continue;  // a signal: the loop condition sees it
    const auto it = running.find(done);
    if (it == running.end()) continue;
    const bool refused = pointStatus(pointDir(sw.opt.out, it->second.first)) == "refused";
    if (WIFEXITED(status) && WEXITSTATUS(status) == 2 && !refused && !sceneError) {
      sceneError = true;
      const std::string log = pointDir(sw.opt.out, it->second.first) + "/log.txt";
      std::fprintf(stderr, "sweep: point %d has a scene error; no more points started:\n%s", it->second.first,
                   readTextFile(log).c_str());
    }
    reportPoint(sw, sw.points[it->second.first],
                std::chrono::duration<double>(Clock::now() - it->second.second).count());
    running.erase(it);
  }
  if (!gStopSignal) return !sceneError;
  // SIGUSR1, not the signal itself: a point that has had the signal too (the terminal's Ctrl-C
  // reaches the whole process group) would take a second one as "end at once", losing the
  // checkpoint and summary of its stop
  for (const auto& [pid, what] : running) kill(pid, SIGUSR1);
  // (a second Ctrl-C interrupts the wait; it reaches the points too, and they end at once)
  for (const auto& [pid, what] : running)
    while (waitpid(pid, nullptr, 0) < 0 && errno == EINTR) continue;
  std::fprintf(stderr, "sweep: stopped by signal %d; rerun the same command to resume%s\n", int(gStopSignal),
               sw.opt.checkpointEvery > 0 ? " (the running points from the checkpoints they wrote on stopping)" : "");
  return false;
}

// results.csv and phase_diagram.png from the point folders. Returns the number of points not done.
int collect(const Sweep& sw) {
  std::string csv = "point";
  for (const SweepAxis& a : sw.axes) csv += "," + a.name;
  // what each run measured, empty where its scene has no such analysis (docs/scenes.md)
  const char* measured[] = {"segregation_intensity", "convection_strength", "convection_strength_error", "field_rms", "field_rms_error", "z_c"};
  csv += ",classification,final_h_rel";
  for (const char* key : measured) csv += std::string(",") + key;
  csv += ",status,wall_time\n";
  std::vector<DiagramPoint> diagram;
  int notDone = 0;
  for (const SweepPoint& p : sw.points) {
    const std::string dir = pointDir(sw.opt.out, p.index), summary = readTextFile(dir + "/summary.json");
    std::string status = pointStatus(dir).value_or(fs::exists(dir + "/log.txt") ? "failed" : "missing");
    if (isOutcome(status) && !pointIsDone(sw, p)) status = "stale";
    notDone += !isOutcome(status);
    const std::string cls = status == "completed" ? jsonValue(summary, "classification").value_or("") : "";
    csv += std::to_string(p.index);
    for (const std::string& v : p.values) csv += "," + v;
    csv += "," + cls + "," + jsonValue(summary, "final_h_rel").value_or("");
    for (const char* key : measured) {
      const std::string v = status == "completed" ? jsonValue(summary, key).value_or("") : "";
      csv += "," + (v == "null" ? std::string() : v);
    }
    csv += "," + status + "," + jsonValue(summary, "wall_time").value_or("") + "\n";
    // f and Gamma from the run itself, else from the grid
    std::optional<std::string> f = jsonValue(summary, "frequency"), g = jsonValue(summary, "gamma");
    for (size_t a = 0; a < sw.axes.size(); ++a) {
      if (!f && sw.axes[a].name == "frequency") f = p.values[a];
      if (!g && sw.axes[a].name == "gamma") g = p.values[a];
    }
    if (f && g && isNumber(*f) && isNumber(*g)) diagram.push_back({std::stod(*f), std::stod(*g), cls.empty() ? status : cls});
  }
  writeFileAtomically(sw.opt.out + "/results.csv", csv);
  const std::string title = fs::path(sw.scenePath).stem().string() + ", t = " + timeText(sw.opt.time) + " s";
  writePhaseDiagram(sw.opt.out + "/phase_diagram.png", diagram, title);
  std::fprintf(stderr, "sweep: wrote %s/results.csv (%zu point%s, %d not done) and %s/phase_diagram.png\n",
               sw.opt.out.c_str(), sw.points.size(), sw.points.size() == 1 ? "" : "s", notDone, sw.opt.out.c_str());
  return notDone;
}

// every point's scene, read and range-checked before any point runs: a value out of range at the
// last point stops the sweep now, not after the hours of the points before it (no particles are
// deposited; guard refusals are found by the points themselves and recorded as refused)
bool pointScenesAreValid(const Sweep& sw) {
  const sim::Scene base = sim::loadScene(resolveScenePath(sw.scenePath));
  for (const SweepPoint& p : sw.points) {
    try {
      sim::Scene scene = base;
      for (const std::string& s : pointOverrides(sw.axes, p, sw.vibration, sw.opt.sets)) sim::applyOverride(scene, s);
      sim::checkSceneValues(scene);
    } catch (const sim::SceneError& e) {
      std::fprintf(stderr, "sweep: point %d/%zu (%s) has a scene error; no point started:\nvibrobed: scene error: %s\n",
                   p.index, sw.points.size(), describe(sw, p).c_str(), e.what());
      return false;
    }
  }
  return true;
}

// How a point not done starts, with a line for those that do not start from t = 0
Pending pendingPoint(const Sweep& sw, const SweepPoint& p) {
  const Start start = howToStart(sw, p);
  if (start == Start::Resume) std::fprintf(stderr, "sweep: point %d resumes from its checkpoint\n", p.index);
  if (start == Start::Finish)
    std::fprintf(stderr, "sweep: point %d has a checkpoint at its end time but no summary; its analyses are written from it\n", p.index);
  return {p.index, start};
}

// sweep --reanalyse: every finished point with a checkpoint gets its summary.json and analyses
// again from this build (`vibrobed run --reanalyse`), then results.csv and the diagram
int reanalysePoints(const Sweep& sw) {
  std::vector<Pending> toRewrite;
  int notDone = 0, noCheckpoint = 0, unstable = 0;
  for (const SweepPoint& p : sw.points) {
    if (sw.opt.point >= 0 && p.index != sw.opt.point) continue;
    const std::string dir = pointDir(sw.opt.out, p.index);
    if (!pointIsDone(sw, p)) ++notDone;
    else if (!fs::exists(dir + "/checkpoint.bin")) ++noCheckpoint;
    else if (jsonValue(readTextFile(dir + "/summary.json"), "status") == "unstable") ++unstable;  // not the run's analyses
    else toRewrite.push_back({p.index, Start::Reanalyse});
  }
  std::fprintf(stderr,
               "sweep: reanalysing %zu points from their checkpoints; kept as they are: %d without a checkpoint (run "
               "with --checkpoint-every to keep one), %d unstable; %d not done (rerun without --reanalyse)\n",
               toRewrite.size(), noCheckpoint, unstable, notDone);
  const bool ran = runPoints(sw, toRewrite);
  if (gStopSignal) return 130;
  if (!ran) return 2;
  if (sw.opt.point >= 0) return notDone == 0 ? 0 : 1;
  return collect(sw) == 0 ? 0 : 1;
}

int runSweep(const SweepOptions& opt) {
  Sweep sw;
  sw.opt = opt;
  sw.scenePath = fs::absolute(resolveScenePath(opt.scene)).string();
  for (const std::string& v : opt.vary) sw.axes.push_back(parseVaryOption(v));
  sw.points = expandGrid(sw.axes);
  sw.vibration = readSceneVibration(sw.scenePath, opt.sets);
  fs::create_directories(opt.out);
  if (opt.collect) return collect(sw) == 0 ? 0 : 1;
  if (opt.point >= int(sw.points.size()))
    throw UsageError("--point " + std::to_string(opt.point) + ": the grid has " +
                                std::to_string(sw.points.size()) + " points (0.." + std::to_string(sw.points.size() - 1) + ")");
  if (opt.reanalyse) return reanalysePoints(sw);
  if (!pointScenesAreValid(sw)) return 2;

  if (opt.point >= 0) {
    if (pointIsDone(sw, sw.points[opt.point])) {
      std::fprintf(stderr, "sweep: point %d already done; skipped\n", opt.point);
      return 0;
    }
    runPoints(sw, {pendingPoint(sw, sw.points[opt.point])});
    if (gStopSignal) return 130;
    return pointIsDone(sw, sw.points[opt.point]) ? 0 : 1;
  }

  std::vector<Pending> pending;
  for (const SweepPoint& p : sw.points)
    if (!pointIsDone(sw, p)) pending.push_back(pendingPoint(sw, p));
  int fromCheckpoint = 0;
  for (const Pending& p : pending) fromCheckpoint += p.start != Start::Fresh;
  const int atOnce = std::min<int>(opt.jobs, int(pending.size())), cores = omp_get_num_procs();
  if (opt.threadsPerJob > 1 && atOnce * opt.threadsPerJob > cores)
    std::fprintf(stderr,
                 "sweep: notice: %d points of %d threads at once on %d cores: %s; --jobs %d keeps them apart\n", atOnce,
                 opt.threadsPerJob, cores, kSharedCoresCost, std::max(1, cores / opt.threadsPerJob));
  std::fprintf(stderr, "sweep: %zu point%s, %zu done, %zu to run (%d from their checkpoints), %d at once\n", sw.points.size(),
               sw.points.size() == 1 ? "" : "s", sw.points.size() - pending.size(), pending.size(), fromCheckpoint, opt.jobs);
  const bool ran = runPoints(sw, pending);
  if (gStopSignal) return 130;
  if (!ran) return 2;
  return collect(sw) == 0 ? 0 : 1;
}

}  // namespace

void registerSweepCommand(CLI::App& root, int& exitCode) {
  auto opt = std::make_shared<SweepOptions>();
  CLI::App* cmd = root.add_subcommand("sweep", "Run a scene over a parameter grid: results.csv, phase_diagram.png");
  cmd->add_option("scene", opt->scene, "Scene file or preset name")->required();
  cmd->add_option("--vary", opt->vary,
                  "name=a:b:step or name=v1,v2 (frequency, gamma, amplitude, pressure or a dotted scene key); "
                  "repeatable, the first varies slowest")
      ->required();
  cmd->add_option("--set", opt->sets, "Override a scene key for every point: key=value (repeatable)");
  cmd->add_option("--time", opt->time, "Simulated time of each point [s] (overrides time.end)")->check(nonNegative());
  cmd->add_option("--out", opt->out, "Sweep folder: point_K/, results.csv, phase_diagram.png")->required();
  cmd->add_option("--jobs", opt->jobs, "Points run at once")->check(CLI::Range(1, 1024));
  cmd->add_option("--threads-per-job", opt->threadsPerJob, "OpenMP threads of each point")->check(CLI::Range(1, 256));
  cmd->add_option("--point", opt->point, "Run only point K (for job arrays); no results.csv")->check(nonNegative());
  CLI::Option* collectFlag = cmd->add_flag("--collect", opt->collect, "Only build results.csv and the diagram from the point folders");
  cmd->add_option("--checkpoint-every", opt->checkpointEvery,
                  "Each point writes point_K/checkpoint.bin every S of simulated time and at its end: a broken point "
                  "resumes from it, a rerun with a later --time runs the finished points on, --reanalyse can use it")
      ->check(positive());
  cmd->add_flag("--reanalyse", opt->reanalyse,
                "Rewrite the summaries and analyses of the finished points from their checkpoints with this build "
                "(no stepping), then results.csv and the diagram")
      ->excludes(collectFlag);
  cmd->callback([opt, &exitCode]() { exitCode = runSweep(*opt); });
}

}  // namespace vibrobed::app
