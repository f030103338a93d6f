// `vibrobed run SCENE`: settle (t < 0), run to time.end, write stats.csv rows per output interval
// and summary.json; progress on stderr; an instability stops the run with a diagnosis.
#include "app/headless_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>

#include <omp.h>
#include <unistd.h>

#include "app/checkpoint_file.h"
#include "app/commands.h"
#include "app/run_analysis.h"
#include "app/run_output.h"
#include "app/scene_analysis.h"
#include "app/scene_files.h"
#include "app/sweep_grid.h"
#include "sim/analysis/bed_stats.h"
#include "sim/check.h"
#include "sim/checkpoint.h"
#include "sim/errors.h"
#include "sim/gas/flow_solver.h"
#include "sim/guard.h"
#include "sim/step.h"

namespace vibrobed::app {

namespace {

bool gProgressOpen = false;  // a progress line without its newline is on stderr

// The progress line on stderr: rewritten in place every second on a terminal; into a file or a
// pipe (a CI log, nohup) a line of its own every 30 s, so that a long run's log stays readable.
struct Progress {
  explicit Progress(double everySeconds) : every(everySeconds >= 0 ? everySeconds : terminal ? 1.0 : 30.0), next(every) {}
  bool terminal = isatty(fileno(stderr)) != 0;
  double every;                          // [s] of wall time between lines (--progress-every)
  double next;                           // [s] wall time of the next line
  double wallAtStart = -1;               // [s] wall time when the run proper began (t = 0, after the settling)

  // t0: where this process started (a resumed run's checkpoint time); the settling before t = 0 is
  // neither in sim/wall nor in the ETA
  void show(double t, double t0, double end, double wall, bool final) {
    const double start = std::max(t0, 0.0);
    const char* lead = terminal ? "\r" : "";
    const char* tail = final || !terminal ? "\n" : "";
    if (t < start) {
      // the whole run's ETA at the settling's pace (the settling steps the same model)
      const double ratio = wall > 0 ? (t - t0) / wall : 0;
      if (ratio > 0 && end > 0)
        std::fprintf(stderr, "%s  settling the bed: t = %.4f s (the run starts at t = 0)  ETA of the run %.0f s   %s", lead, t,
                     (end - t) / ratio, tail);
      else
        std::fprintf(stderr, "%s  settling the bed: t = %.4f s (the run starts at t = 0)   %s", lead, t, tail);
    } else {
      const double done = end > 0 ? std::clamp(t / end, 0.0, 1.0) : 1.0;
      const double seconds = wall - wallAtStart;
      const double ratio = seconds > 0 ? (t - start) / seconds : 0;
      const double eta = ratio > 0 ? std::max(end - t, 0.0) / ratio : 0;
      std::fprintf(stderr, "%s  %5.1f %%  t = %.4f s  sim/wall = %.3g  ETA %.0f s   %s", lead, 100 * done, t, ratio, eta, tail);
    }
    std::fflush(stderr);
    gProgressOpen = *tail == '\0';
  }
};

// SIGINT / SIGTERM: finish the step, write the checkpoint (if the run keeps one), the summary and the
// analyses so far, stop. A second one of these while that runs ends the process at once.
volatile std::sig_atomic_t gStopSignal = 0;
volatile std::sig_atomic_t gStopSignalsSeen = 0;  // SIGINT / SIGTERM only
extern "C" void onStopSignal(int signal) {
  if (gStopSignalsSeen != 0) {
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  gStopSignalsSeen = 1;
  gStopSignal = signal;  // named in the diagnosis rather than a sweep's SIGUSR1
}
// SIGUSR1: the same stop, but it never counts towards the second signal that ends the process at
// once, before or after a SIGINT / SIGTERM (a run of several threads may handle two signals in
// either order). A sweep sends it to its points when it stops: on a terminal's Ctrl-C, or Slurm's
// SIGTERM to every process of a job step, the points have had their own signal as well.
extern "C" void onStopRequest(int signal) {
  if (gStopSignal == 0) gStopSignal = signal;
}

// What one segment of a run (one process) did, for summary.json.
struct SegmentFacts {
  std::string status = "completed", diagnosis;
  bool resumed = false;
  double resumeTime = 0;       // [s] the checkpoint this segment started from
  std::string checkpointPath;  // empty: the run keeps no checkpoint
  int checkpointsWritten = 0;
  double checkpointSeconds = 0, wallSeconds = 0;
  int statsRows = 0;
};

// summary.json of a run at its present state, with its analyses (which also write profile.csv,
// cycle.csv, velocity_field.csv, trajectory.csv into OUT)
JsonObject runSummary(const sim::Compiled& compiled, const sim::Workspace& work, const SegmentFacts& facts,
                      RunAnalysis& analysis, FieldAnalysis& field, ImpactAnalysis& impact, const std::string& out) {
  const sim::Model& model = compiled.model;
  const sim::State& state = compiled.state;
  const sim::Profile& p = work.profile;
  const double particleSteps = static_cast<double>(p.steps) * state.nParticles;
  JsonObject summary;
  summary.add("scene", model.name);
  summary.add("scene_file", model.sourcePath);
  summary.add("status", facts.status);
  if (!facts.diagnosis.empty()) summary.add("diagnosis", facts.diagnosis);
  std::string notices = "[";
  for (const std::string& n : compiled.notices) notices += (notices.size() > 1 ? ", " : "") + jsonEscape(n);
  summary.addRaw("notices", notices + "]");
  summary.add("particles", state.nParticles);
  summary.add("simulated_time", state.time);
  if (facts.resumed) summary.add("resumed_from", facts.resumeTime);
  if (!facts.checkpointPath.empty()) {
    summary.add("checkpoint", facts.checkpointPath);
    summary.add("checkpoints_written", facts.checkpointsWritten);
    summary.add("checkpoint_seconds", facts.checkpointSeconds);
  }
  summary.add("steps", static_cast<long long>(state.step));
  summary.add("steps_this_segment", static_cast<long long>(p.steps));
  summary.add("particle_time_step", model.particleTimeStep);
  summary.add("steps_per_contact", model.stepsPerContact);
  summary.add("threads", work.nThreads);
  summary.add("wall_time", facts.wallSeconds);
  summary.add("particle_steps_per_s", facts.wallSeconds > 0 ? particleSteps / facts.wallSeconds : 0.0);
  summary.add("neighbor_rebuilds", static_cast<long long>(work.neighbors.builds));
  summary.add("gas", model.gas.enabled);
  if (model.gas.enabled) {
    const sim::GasStats g = sim::gasStats(model, state, work);
    summary.add("gas_cells", model.gas.nCells());
    summary.add("gas_steps", static_cast<long long>(p.gasSteps));
    summary.add("gas_cells_per_s", p.gas > 0 ? static_cast<double>(model.gas.nCells()) * p.gasSteps / p.gas : 0.0);
    summary.add("gas_mass_change", g.relativeMassChange);
    summary.add("gas_and_coupling_fraction", p.total > 0 ? (p.gas + p.voidFraction + p.drag) / p.total : 0.0);
  }
  summary.add("stats_rows", facts.statsRows);
  summary.add("final_h_rel", sim::computeBedStats(model, state, false).hRel);
  if (facts.status != "unstable") {  // an interrupted run writes its analyses so far (a resumed one replaces them)
    analysis.write(model, state, out, summary);  // profile.csv, cycle.csv
    field.write(model, out, summary);            // velocity_field.csv, histograms
  }
  impact.write(model, out, summary);             // trajectory.csv (also after an instability)
  std::string profile = "{";
  const std::pair<const char*, double> stages[] = {
      {"neighbor_list", p.neighborList}, {"body_forces", p.bodyForces}, {"contacts", p.contacts}, {"walls", p.walls},
      {"drag", p.drag}, {"integrate", p.integrate}, {"void_fraction", p.voidFraction}, {"gas", p.gas},
      {"check", p.check}, {"total", p.total}};
  for (const auto& [name, sec] : stages) profile += std::string(profile.size() > 1 ? ", " : "") + "\"" + name + "\": " + std::to_string(sec);
  summary.addRaw("profile_seconds", profile + "}");
  summary.add("vibrobed_version", VIBROBED_VERSION);
  return summary;
}

// OUT/checkpoint.bin into the run's state, progress and analyses (`what`: the option, for errors)
void loadCheckpoint(const std::string& path, std::uint64_t fingerprint, const char* what, int threads, sim::Compiled& compiled,
                    sim::Workspace& work, RunProgress& run, RunAnalysis& analysis, FieldAnalysis& field,
                    ImpactAnalysis& impact) {
  const std::string payload = readCheckpointFile(path, fingerprint, what);
  sim::ArchiveReader in(payload);
  in.tag("RUNP");
  in.pod(run);
  sim::loadSimulation(in, compiled.model, compiled.state, work, threads);
  analysis.load(in);
  field.load(in);
  impact.load(in);
  if (!in.atEnd()) throw std::runtime_error(std::string(what) + ": " + path + ": unexpected data after the analyses");
}

// `run --reanalyse`: the analyses and summary.json of a run from its checkpoint, by this build,
// without stepping. stats.csv, the frames and the checkpoint are left as they are; the segment's
// figures (status, wall time, speed, profile) are kept from the run's own summary.json when it
// is of the checkpoint's time.
int reanalyseRun(const RunOptions& opt, sim::Compiled& compiled, const std::string& out) {
  const sim::Model& model = compiled.model;
  const sim::State& state = compiled.state;
  const std::string checkpointPath = out + "/checkpoint.bin";
  sim::Workspace work;
  sim::prepareWorkspace(model, compiled.state, work, opt.threads);
  RunAnalysis analysis(model);
  FieldAnalysis field(model);
  ImpactAnalysis impact(model);
  RunProgress run;
  loadCheckpoint(checkpointPath, sceneFingerprint(model.sourcePath, opt.sets), "--reanalyse", opt.threads, compiled, work,
                 run, analysis, field, impact);

  const std::string old = readTextFile(out + "/summary.json");
  const std::optional<std::string> oldTime = jsonValue(old, "simulated_time");
  char* end = nullptr;
  const double summaryTime = oldTime ? std::strtod(oldTime->c_str(), &end) : 0;
  const bool sameSegment = oldTime && end && *end == '\0' && std::abs(summaryTime - state.time) < 0.5 * model.particleTimeStep;
  SegmentFacts facts;
  facts.checkpointPath = checkpointPath;
  facts.statsRows = run.statsRows;
  if (sameSegment) {
    facts.status = jsonValue(old, "status").value_or("completed");
    facts.diagnosis = jsonValue(old, "diagnosis").value_or("");
    facts.resumed = jsonValue(old, "resumed_from").has_value();
  } else if (state.time < model.endTime - 0.5 * model.particleTimeStep) {
    facts.status = "interrupted";
    facts.diagnosis = "reanalysed from the checkpoint at t = " + std::to_string(state.time) + " s, before the end time " +
                      std::to_string(model.endTime) + " s";
  }
  if (jsonValue(old, "status").value_or("") == "unstable")
    throw std::runtime_error("--reanalyse: " + out + "/summary.json says the run went unstable after its checkpoint: the "
                             "checkpoint's analyses would not be the run's");
  std::fprintf(stderr, "vibrobed: reanalysing %s at t = %.6g s (step %lld)%s\n", checkpointPath.c_str(), state.time,
               state.step, sameSegment ? "" : "; no summary.json of that time, so the segment's figures (status, wall time) are not kept");
  JsonObject summary = runSummary(compiled, work, facts, analysis, field, impact, out);
  if (sameSegment) {
    for (const char* key : {"resumed_from", "checkpoints_written", "checkpoint_seconds", "steps_this_segment", "threads",
                            "wall_time", "particle_steps_per_s", "neighbor_rebuilds", "gas_steps", "gas_cells_per_s",
                            "gas_and_coupling_fraction", "stats_rows", "profile_seconds", "vibrobed_version"})
      if (const std::optional<std::string> v = summaryRawValue(old, key)) summary.setRaw(key, *v);
  }
  summary.add("reanalysed_by", VIBROBED_VERSION);
  summary.write(out + "/summary.json");
  std::fprintf(stderr, "vibrobed: wrote %s/summary.json (stats.csv untouched)\n", out.c_str());
  return 0;
}

// Options that do not go together, refused before the scene compiles (a thesis-size deposit
// takes minutes) and before any file is written: exit code 64 (app/usage_error.h).
void checkOptionsGoTogether(const RunOptions& opt) {
  const bool checkpointing = opt.checkpointEvery > 0 || opt.resume;
  if (opt.reanalyse && checkpointing)
    throw UsageError("--reanalyse does not step the run: it cannot be combined with --resume or --checkpoint-every");
  if (opt.reanalyse && (opt.frames.requested() || opt.piv.enabled))
    throw UsageError("--reanalyse writes no frames or PIV pairs: the run's own are kept");
  if (checkpointing && opt.piv.enabled)
    throw UsageError("--piv cannot be combined with --checkpoint-every or --resume: the PIV image pairs of a run "
                     "are not checkpointed");
  checkFrameOptions(opt.frames);
}

}  // namespace

int runHeadless(const RunOptions& opt) {
  checkOptionsGoTogether(opt);
  std::vector<std::string> sets = opt.sets;
  if (opt.time >= 0) sets.push_back(endTimeOverride(opt.time));
  const std::string out = opt.out.empty() ? "out/" + std::filesystem::path(opt.scene).stem().string() : opt.out;
  sim::Compiled compiled = [&] {
    try {
      return loadAndCompile(opt.scene, sets);
    } catch (const sim::GuardRefusal& e) {
      // values each in range, a combination the guard refuses: said in DIR/refused.json too (not
      // in summary.json, which may be an earlier run's), so that a sweep can tell such a point
      // from a mistake in its grid (app/sweep.cpp)
      std::filesystem::create_directories(out);
      JsonObject refused;
      refused.add("scene_file", opt.scene);
      refused.add("status", "refused");
      refused.add("diagnosis", e.what());
      refused.add("refused_key", e.key);
      refused.add("allowed", e.allowed);
      refused.add("vibrobed_version", VIBROBED_VERSION);
      refused.write(out + "/refused.json");
      throw;
    }
  }();
  const sim::Model& model = compiled.model;
  sim::State& state = compiled.state;
  std::filesystem::create_directories(out);
  std::filesystem::remove(out + "/refused.json");  // an earlier refusal in this folder
  if (opt.reanalyse) return reanalyseRun(opt, compiled, out);

  const bool checkpointing = opt.checkpointEvery > 0 || opt.resume;
  const std::string checkpointPath = out + "/checkpoint.bin";
  const std::uint64_t fingerprint = checkpointing ? sceneFingerprint(model.sourcePath, opt.sets) : 0;

  sim::Workspace work;
  sim::prepareWorkspace(model, state, work, opt.threads);
  RunAnalysis analysis(model);
  FieldAnalysis field(model);    // [analysis] velocity_field (thesis ch. 3, 5)
  ImpactAnalysis impact(model);  // [intruder] (thesis ch. 6)
  RunProgress run;
  run.runStart = std::max(0.0, state.time);
  run.checkpointEvery = opt.checkpointEvery;
  double resumeTime = 0;  // [s] where this segment started from the checkpoint (--resume)
  if (opt.resume) {
    loadCheckpoint(checkpointPath, fingerprint, "--resume", opt.threads, compiled, work, run, analysis, field, impact);
    if (opt.checkpointEvery > 0) run.checkpointEvery = opt.checkpointEvery;
    resumeTime = state.time;
    if (state.time >= model.endTime - 0.5 * model.particleTimeStep)
      throw std::runtime_error("--resume: the checkpoint is at t = " + std::to_string(state.time) + " s, the end time is " +
                               std::to_string(model.endTime) + " s: give a later --time to run on");
    std::fprintf(stderr, "vibrobed: resuming from %s at t = %.6g s (step %lld)\n", checkpointPath.c_str(), state.time, state.step);
  }
  std::unique_ptr<StatsWriter> statsFile = opt.resume ? std::make_unique<StatsWriter>(out + "/stats.csv", model, run.statsRows)
                                                      : std::make_unique<StatsWriter>(out + "/stats.csv", model);
  StatsWriter& stats = *statsFile;
  if (!stats.addedColumns().empty()) {
    std::string added;
    for (const std::string& c : stats.addedColumns()) added += (added.empty() ? "" : ", ") + c;
    std::fprintf(stderr, "vibrobed: notice: %s/stats.csv was begun by an earlier build: %s added, empty in its %d rows before the checkpoint\n",
                 out.c_str(), added.c_str(), stats.rows());
  }
  if (const int cores = omp_get_num_procs(); opt.threads > cores)
    compiled.notices.push_back("--threads " + std::to_string(opt.threads) + " on " + std::to_string(cores) +
                               " cores: " + kSharedCoresCost + "; --threads " +
                               std::to_string(cores) + " is the most this machine runs at full speed");
  for (const std::string& n : compiled.notices) std::fprintf(stderr, "vibrobed: notice: %s\n", n.c_str());
  std::fprintf(stderr, "vibrobed run %s: %d particles, dt = %.4g s (K_N = %.3g), %d sub-steps per DT, %s\n",
               model.name.c_str(), state.nParticles, model.particleTimeStep, model.stepsPerContact,
               model.particleStepsPerGasStep, model.gas.enabled ? "gas on" : "vacuum (no gas stages)");

  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  const double startTime = state.time;  // > 0 after --resume
  auto wall = [&start]() { return std::chrono::duration<double>(Clock::now() - start).count(); };
  double& nextOutput = run.nextOutput;
  Progress progressLine(opt.progressEvery);
  if (startTime >= 0) progressLine.wallAtStart = 0;  // resumed, or nothing to settle: the run proper starts at once
  std::string status = "completed", diagnosis;
  int exitCode = 0;
  const double eps = 0.5 * model.particleTimeStep;
  FrameOutput frames(opt.frames, model, run.runStart, out);  // no GL unless frames are asked for
  if (opt.resume) frames.resumeAfter(state.time, run.framesWritten);
  PivOutput piv(opt.piv, model, std::max(0.0, state.time), out);  // no GL unless --piv
  double nextCheckpoint = std::numeric_limits<double>::infinity();
  auto advanceCheckpoint = [&]() {
    if (run.checkpointEvery <= 0) return;
    nextCheckpoint = std::ceil((state.time + eps) / run.checkpointEvery) * run.checkpointEvery;
    if (nextCheckpoint <= state.time + eps) nextCheckpoint += run.checkpointEvery;
  };
  advanceCheckpoint();
  // the run's progress, the simulation and the analyses (a resumed run goes on bit for bit)
  int checkpointsWritten = 0;
  double checkpointSeconds = 0;  // wall time spent writing them
  auto checkpoint = [&](int statsRows) {
    const double begin = wall();
    run.statsRows = statsRows;
    run.framesWritten = frames.framesWritten();
    sim::ArchiveWriter payload;
    payload.tag("RUNP");
    payload.pod(run);
    sim::saveSimulation(payload, state, work);
    analysis.save(payload);
    field.save(payload);
    impact.save(payload);
    writeCheckpointFile(checkpointPath, fingerprint, payload.bytes());
    ++checkpointsWritten;
    checkpointSeconds += wall() - begin;
  };
  gStopSignal = 0;
  gStopSignalsSeen = 0;
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
  std::signal(SIGUSR1, onStopRequest);
  try {
    while (state.time < model.endTime - eps) {
      if (frames.wantsFrameAt(state.time)) frames.capture(model, state);
      if (piv.wantsCaptureAt(state.time)) piv.capture(model, state);
      if (state.time >= nextOutput - eps) {
        sim::checkState(model, state, work);  // nothing unchecked reaches a file
        stats.writeRow(model, state, work);
        nextOutput += model.outputInterval;
      }
      const int stopSignal = gStopSignal;
      if (stopSignal != 0 || (checkpointing && state.time >= nextCheckpoint - eps)) {
        sim::checkState(model, state, work);  // nothing unchecked reaches a checkpoint or the summary
        if (checkpointing) {
          checkpoint(stats.rows());
          advanceCheckpoint();
        }
        if (stopSignal != 0) {
          status = "interrupted";
          diagnosis = std::string("stopped by ") + (stopSignal == SIGINT ? "SIGINT" : stopSignal == SIGTERM ? "SIGTERM" : "SIGUSR1") + " at t = " +
                      std::to_string(state.time) + " s; " +
                      (checkpointing ? "continue with --resume" : "no checkpoint (--checkpoint-every S makes a run resumable)");
          exitCode = 128 + stopSignal;
          break;
        }
      }
      sim::step(model, state, work);
      analysis.afterStep(model, state);
      field.afterStep(model, state);
      impact.afterStep(model, state);
      if (progressLine.wallAtStart < 0 && state.time >= 0) progressLine.wallAtStart = wall();
      if (!opt.quiet && wall() > progressLine.next) {
        progressLine.show(state.time, startTime, model.endTime, wall(), false);
        progressLine.next = wall() + progressLine.every;
      }
    }
    if (status == "completed") {
      sim::checkState(model, state, work);
      // the end row; a resumed run drops it again when it falls between the output times
      const bool endRowOnGrid = state.time >= nextOutput - eps;
      stats.writeRow(model, state, work);
      if (endRowOnGrid) nextOutput += model.outputInterval;
      if (frames.wantsFrameAt(state.time)) frames.capture(model, state);
      if (piv.wantsCaptureAt(state.time)) piv.capture(model, state);
      piv.finish(model);
      if (checkpointing) checkpoint(stats.rows() - (endRowOnGrid ? 0 : 1));  // a later --resume --time T runs on
    }
  } catch (const sim::Instability& e) {
    status = "unstable";
    diagnosis = e.what();
    exitCode = 3;
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  std::signal(SIGUSR1, SIG_IGN);  // a sweep's stop request arriving now must not kill the run before its summary
  const double seconds = wall();
  if (!opt.quiet) progressLine.show(state.time, startTime, model.endTime, seconds, true);
  if (!frames.finish() && exitCode == 0) exitCode = 1;
  if (frames.framesWritten() > 0 && !frames.framesDir().empty()) std::fprintf(stderr, "vibrobed: %d frames in %s\n", frames.framesWritten(), frames.framesDir().c_str());

  SegmentFacts facts;
  facts.status = status;
  facts.diagnosis = diagnosis;
  facts.resumed = opt.resume;
  facts.resumeTime = resumeTime;
  facts.checkpointPath = checkpointing ? checkpointPath : "";
  facts.checkpointsWritten = checkpointsWritten;
  facts.checkpointSeconds = checkpointSeconds;
  facts.wallSeconds = seconds;
  facts.statsRows = stats.rows();
  JsonObject summary = runSummary(compiled, work, facts, analysis, field, impact, out);
  summary.write(out + "/summary.json");
  if (exitCode != 0 && !diagnosis.empty()) std::fprintf(stderr, "vibrobed: %s\nvibrobed: files kept in %s\n", diagnosis.c_str(), out.c_str());
  else std::fprintf(stderr, "vibrobed: wrote %s/stats.csv (%d rows) and %s/summary.json\n", out.c_str(), stats.rows(), out.c_str());
  return exitCode;
}

void registerRunCommand(CLI::App& root, int& exitCode) {
  auto opt = std::make_shared<RunOptions>();
  CLI::App* cmd = root.add_subcommand("run", "Run a scene headlessly: stats.csv, summary.json (and frames)");
  cmd->add_option("scene", opt->scene, "Scene file or preset name (see `vibrobed scenes`)")->required();
  cmd->add_option("--set", opt->sets, "Override a scene key: key=value (repeatable)");
  cmd->add_option("--time", opt->time, "Simulated time [s] (overrides time.end)")->check(nonNegative());
  cmd->add_option("--out", opt->out, "Output folder (default out/<scene>)");
  cmd->add_option("--threads", opt->threads, "OpenMP threads")->check(CLI::Range(1, 256));
  cmd->add_flag("--quiet", opt->quiet, "No progress line");
  cmd->add_option("--progress-every", opt->progressEvery,
                  "Seconds of wall time between progress lines (default 1 on a terminal, 30 into a file or pipe)")
      ->check(nonNegative());
  cmd->add_option("--checkpoint-every", opt->checkpointEvery,
                  "Write OUT/checkpoint.bin every S simulated seconds, at the end and on SIGINT/SIGTERM/SIGUSR1")
      ->check(positive());
  cmd->add_flag("--resume", opt->resume,
                "Continue from OUT/checkpoint.bin (same scene and --set; --time may be later, --threads may differ)");
  cmd->add_flag("--reanalyse", opt->reanalyse,
                "Rewrite OUT/summary.json and the analysis files from OUT/checkpoint.bin with this build, without "
                "stepping (same scene and --set); stats.csv and frames stay as they are");
  addFrameOptions(*cmd, opt->frames);
  addPivRunOptions(*cmd, opt->piv);
  cmd->callback([opt, &exitCode]() { exitCode = runHeadless(*opt); });
}

void printRunNotice(const std::string& line) {
  std::fprintf(stderr, "%s%s\n", gProgressOpen ? "\n" : "", line.c_str());
  std::fflush(stderr);
  gProgressOpen = false;
}

}  // namespace vibrobed::app
