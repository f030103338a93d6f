// `vibrobed bench throughput` and `bench skipping` (issue 7): particle-steps/s of the chapter-3 bed
// and S1 on 1 and 2 threads, its growth with N, gas cells/s, OSMesa frames/s; and the speed-ups of
// the stages step() skips (no gas, no tangential history at mu = 0, 2-D gas, no frames), measured
// interleaved in one run so that the ratios hold on a loaded machine.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <sstream>

#include "app/bench.h"
#include "app/scene_files.h"
#include "app/bench_frames.h"
#include "sim/scene/compile_scene.h"
#include "sim/step.h"

namespace vibrobed::app {

namespace {

std::string chapter3Bed(int particles, double width) {
  std::ostringstream s;
  s << R"(
[scene]
name = "bench chapter-3 bed"
[box]
size = [)" << width << R"(, 0.015, 0.400]
[[species]]
name = "glass"
density = 2525
radius = 1.2365e-3
count = )" << particles << R"(
[contact]
normal_stiffness = 20000
restitution_normal = 0.97
restitution_tangential = 0.33
friction = 0.1
[time]
steps_per_contact = 10
[packing]
candidates = 8
)";
  return s.str();
}

double timeSteps(const sim::Model& model, sim::State& state, sim::Workspace& work, long long particleSteps) {
  const double t0 = secondsSince(0);
  const long long target = work.profile.steps + particleSteps;
  while (work.profile.steps < target) sim::step(model, state, work);
  return secondsSince(t0);
}

double neighborsPerParticle(const sim::State& s, const sim::Workspace& w) {
  return s.nParticles ? double(w.neighbors.partner.size()) / s.nParticles : 0;
}

int pick(BenchSize s, int tiny, int quick, int full) { return s == BenchSize::Tiny ? tiny : s == BenchSize::Quick ? quick : full; }
double pick(BenchSize s, double tiny, double quick, double full) {
  return s == BenchSize::Tiny ? tiny : s == BenchSize::Quick ? quick : full;
}

// a compiled scene settled for `settle` s (time starts at -settle_time as in `vibrobed run`)
sim::Compiled settledScene(const std::string& scene, std::vector<std::string> sets, double settle, int threads) {
  sets.push_back("packing.settle_time=" + std::to_string(settle));
  sim::Compiled c = loadAndCompile(scene, sets);
  sim::Workspace w;
  sim::prepareWorkspace(c.model, c.state, w, threads);
  while (c.state.time < 0) sim::step(c.model, c.state, w);
  return c;
}

std::string gasColumnScene(int cells) {
  const std::string n = std::to_string(cells);
  return "[box]\nsize = [8.25e-3, 6.5e-4, 8.25e-3]\n[[species]]\nname = \"glass\"\ndensity = 2525\nradius = 55e-6\n"
         "count = 0\n[contact]\nnormal_stiffness = 20\n[vibration]\nfrequency = 55\namplitude = 0.9e-3\n"
         "[gas]\npressure = 101325\ncells = [" + n + ", 1, " + n + "]\ntime_step = 2.5e-5\n";
}

}  // namespace

std::vector<DemTiming> timeChapter3Bed(int particles, double width, double settleTime, int steps,
                                       const std::vector<int>& threads, const std::vector<std::string>& phases) {
  sim::Compiled base = sim::compileScene(sim::parseScene(chapter3Bed(particles, width), "bench-chapter3"));
  const sim::Model& model = base.model;
  // settle once (not timed) on one thread (threads barely gain on a loaded machine), then time each
  // phase per thread count from that state
  sim::State settled = base.state;
  sim::Workspace work;
  sim::prepareWorkspace(model, settled, work, 1);
  const long long settleSteps = std::llround(settleTime / model.particleTimeStep);
  std::fprintf(stderr, "chapter-3 bed: %d particles, box %.4g m wide, dt = %.4g s, settling %lld steps...\n",
               settled.nParticles, width, model.particleTimeStep, settleSteps);
  timeSteps(model, settled, work, settleSteps);
  std::vector<DemTiming> out;
  for (const std::string& phase : phases) {
    sim::Model m = model;
    if (phase == "vibrated") {
      m.vibration.amplitude = 2.5e-3;
      m.vibration.frequency = 30;
      m.vibration.startTime = settled.time;
    }
    for (int n : threads) {
      sim::State st = settled;
      sim::Workspace w;
      sim::prepareWorkspace(m, st, w, n);
      if (phase == "vibrated") timeSteps(m, st, w, steps / 4);  // reach the vibrated regime
      w.profile.reset();
      DemTiming t;
      t.phase = phase;
      t.threads = n;
      t.particles = st.nParticles;
      t.steps = steps;
      const double cpu0 = cpuSeconds();
      t.seconds = timeSteps(m, st, w, steps);
      t.cpuSeconds = cpuSeconds() - cpu0;
      t.rate = double(steps) * st.nParticles / t.seconds;
      t.contactsPerParticle = neighborsPerParticle(st, w);
      t.profile = w.profile;
      out.push_back(t);
    }
  }
  return out;
}

void benchThroughput(const BenchOptions& o) {
  const BenchSize z = o.size;
  std::vector<int> threads{1};
  if (o.threads > 1) threads.push_back(o.threads);

  // 1. the chapter-3 bed and S1, 1 and 2 threads
  BenchTable dem{"throughput_dem", {"case", "particles", "threads", "particle_steps", "seconds", "particle_steps_per_s"}, {}};
  const int bedN = pick(z, 1000, 5000, 20000);
  for (const DemTiming& t : timeChapter3Bed(bedN, 0.145 * bedN / 20000.0, pick(z, 0.02, 0.05, 0.5), pick(z, 200, 1500, 10000),
                                            threads, {"static", "vibrated"}))
    dem.add("chapter3-" + t.phase, {double(t.particles), double(t.threads), double(t.steps), t.seconds, t.rate});
  const std::string s1 = z == BenchSize::Full ? "bronze-glass" : "bronze-glass-small";
  std::vector<std::string> s1Sets;
  if (z == BenchSize::Tiny) s1Sets = {"species[0].count=150", "species[1].count=450"};
  const sim::Compiled s1Settled = settledScene(s1, s1Sets, pick(z, 0.002, 0.005, 0.01), 1);
  BenchTable gas{"throughput_gas", {"case", "cells", "gas_steps", "seconds", "cells_per_s"}, {}};
  sim::State s1Last;
  int lastThreads = 0;
  for (int n : threads) {
    sim::State st = s1Settled.state;
    sim::Workspace w;
    sim::prepareWorkspace(s1Settled.model, st, w, n);
    if (w.nThreads == lastThreads) continue;  // a small bed runs on one thread whatever was asked
    lastThreads = w.nThreads;
    const long long steps = (long long)pick(z, 10, 40, 100) * s1Settled.model.particleStepsPerGasStep;
    const double sec = timeSteps(s1Settled.model, st, w, steps);
    dem.add(s1, {double(st.nParticles), double(w.nThreads), double(steps), sec, steps * st.nParticles / sec});
    const int cells = s1Settled.model.gas.nCells();
    gas.add(s1 + "-" + std::to_string(w.nThreads) + "thread", {double(cells), double(w.profile.gasSteps), w.profile.gas,
                                                               cells * w.profile.gasSteps / w.profile.gas});
    s1Last = st;
  }
  writeTable(o, dem);

  // 2. gas cells/s: the G1 empty column through step()
  for (int cells : z == BenchSize::Full ? std::vector<int>{25, 50} : std::vector<int>{25}) {
    sim::Compiled c = sim::compileScene(sim::parseScene(gasColumnScene(cells), "bench-gas-column"));
    sim::Workspace w;
    sim::prepareWorkspace(c.model, c.state, w, 1);
    const int steps = pick(z, 20, 200, 1000);
    for (int k = 0; k < steps; ++k) sim::step(c.model, c.state, w);
    gas.add("G1-column-" + std::to_string(cells), {double(cells * cells), double(steps), w.profile.gas,
                                                    double(cells) * cells * steps / w.profile.gas});
  }
  writeTable(o, gas);

  // 3. frames/s through OSMesa at 1280 x 720 of the S1 state
  BenchTable frames{"throughput_frames", {"case", "particles", "width", "height", "frames", "seconds", "frames_per_s", "cpu_ms_per_frame"}, {}};
  {
    const int n = pick(z, 3, 10, 30), W = z == BenchSize::Tiny ? 320 : 1280, H = z == BenchSize::Tiny ? 180 : 720;
    const FrameTiming t = timeFrames(s1Settled.model, s1Last, W, H, n);
    frames.add(s1, {double(s1Last.nParticles), double(W), double(H), double(n), t.seconds, n / t.seconds, 1e3 * t.cpu / n});
  }
  writeTable(o, frames);

  // 4. cost against N: the chapter-3 bed widened with N (same bed height), static after settling
  BenchTable scaling{"throughput_scaling", {"particles", "threads", "particle_steps", "seconds", "particle_steps_per_s",
                                            "cpu_s", "particle_steps_per_cpu_s", "neighbors_per_particle", "neighbor_s",
                                            "contacts_s", "walls_s", "integrate_s", "relative_to_10k",
                                            "cpu_relative_to_10k"}, {}};
  const std::vector<int> counts = z == BenchSize::Tiny ? std::vector<int>{1000, 2000}
                                  : z == BenchSize::Quick ? std::vector<int>{5000, 10000, 20000}
                                                          : std::vector<int>{5000, 10000, 20000, 40000, 80000};
  std::vector<int> scalingThreads{1};
  if (z == BenchSize::Full && o.threads > 1) scalingThreads.push_back(o.threads);
  render::PlotPanel scalePanel{"Cost against N (chapter-3 bed)", "particles", "particle-steps/s", true, false, {}};
  for (size_t ti = 0; ti < scalingThreads.size(); ++ti) {
    std::vector<DemTiming> runs;
    for (int n : counts) {
      const DemTiming t = timeChapter3Bed(n, 0.145 * n / 20000.0, pick(z, 0.01, 0.02, 0.1), pick(z, 100, 300, 2000),
                                          {scalingThreads[ti]}, {"static"})[0];
      runs.push_back(t);
    }
    // the reference: 10k particles (the smallest count when 10k is not in the set)
    const DemTiming* reference = &runs.front();
    for (const DemTiming& t : runs)
      if (t.particles == 10000) reference = &t;
    auto perCpu = [](const DemTiming& t) { return double(t.steps) * t.particles / t.cpuSeconds; };
    std::vector<double> x, y, yc;
    for (const DemTiming& t : runs) {
      const sim::Profile& p = t.profile;
      scaling.add({double(t.particles), double(t.threads), double(t.steps), t.seconds, t.rate, t.cpuSeconds, perCpu(t),
                   t.contactsPerParticle, p.neighborList, p.contacts, p.walls, p.integrate, t.rate / reference->rate,
                   perCpu(t) / perCpu(*reference)});
      x.push_back(t.particles);
      y.push_back(t.rate);
      yc.push_back(perCpu(t));
    }
    const std::string name = std::to_string(scalingThreads[ti]) + " thread" + (scalingThreads[ti] > 1 ? "s" : "");
    scalePanel.series.push_back(series(name + ", per wall s", x, y, int(2 * ti)));
    scalePanel.series.push_back(series(name + ", per CPU s", x, yc, int(2 * ti + 1)));
  }
  writeTable(o, scaling);

  render::PlotPanel bars{"Throughput", "case", "particle-steps/s", false, true, {}};
  for (size_t r = 0; r < dem.rows.size(); ++r) {
    render::PlotSeries b = series(dem.rows[r][0] + " " + dem.rows[r][2] + "T", {double(r + 1)},
                                  {std::stod(dem.rows[r][5])}, int(r));
    b.bars = true;
    b.line = b.markers = false;
    bars.series.push_back(b);
  }
  writePlot(o, "throughput", {scalePanel, bars}, 2);
}

namespace {

// One variant of a skip comparison: its own model, state and workspace, stepped in chunks.
struct Variant {
  std::string name;
  sim::Model model;
  sim::State state;
  sim::Workspace work;
  double seconds = 0;      // wall time of the timed chunks
  double cpu = 0;          // CPU time of the process in them (load-independent on one thread)
  double frameSeconds = 0;  // of which rendering
  long long steps = 0;
  double frameInterval = 0;  // > 0: a frame every this much simulated time
  double nextFrame = 0;
  std::unique_ptr<FrameRecorder> recorder;
};

using StageTime = std::function<double(const Variant&)>;

std::unique_ptr<Variant> makeVariant(const std::string& name, const sim::Compiled& c, int threads,
                                     const std::function<void(sim::Model&)>& change = {}) {
  auto v = std::make_unique<Variant>();
  v->name = name;
  v->model = c.model;
  if (change) change(v->model);
  v->state = c.state;
  sim::prepareWorkspace(v->model, v->state, v->work, threads);
  return v;
}

void runChunk(Variant& v, long long particleSteps) {
  const double t0 = secondsSince(0), cpu0 = cpuSeconds();
  const long long target = v.work.profile.steps + particleSteps;
  while (v.work.profile.steps < target) {
    sim::step(v.model, v.state, v.work);
    if (v.frameInterval > 0 && v.state.time >= v.nextFrame) {
      const double f0 = secondsSince(0);
      v.recorder->draw(v.model, v.state);
      v.frameSeconds += secondsSince(f0);
      v.nextFrame += v.frameInterval;
    }
  }
  v.seconds += secondsSince(t0);
  v.cpu += cpuSeconds() - cpu0;
  v.steps += particleSteps;
}

}  // namespace

void benchSkipping(const BenchOptions& o) {
  const BenchSize z = o.size;
  std::vector<std::string> sets;
  if (z == BenchSize::Tiny) sets = {"species[0].count=150", "species[1].count=450"};
  const double settle = pick(z, 0.002, 0.01, 0.02);
  // every variant starts from this one settled S1-small state; each changes only the Model, so
  // the two sides of a comparison step the same bed and differ only by the skipped work
  const sim::Compiled gas = settledScene("bronze-glass-small", sets, settle, 1);
  auto noGas = [](sim::Model& m) { m.gas.enabled = false; };
  auto frictionless = [](sim::Model& m) {
    for (sim::PairParameters& p : m.pairs) p.friction = 0;
    for (sim::PairParameters& p : m.wallPairs) p.friction = 0;
    m.tangentialHistory = false;  // what compileScene decides when every mu is 0
  };
  const int per = gas.model.particleStepsPerGasStep;
  const long long chunk = (long long)pick(z, 5, 40, 200) * per;
  const int rounds = pick(z, 2, 3, 6);

  auto dragAndGas = [](const Variant& v) { return v.work.profile.gas + v.work.profile.voidFraction + v.work.profile.drag; };
  auto dem = [](const Variant& v) {
    const sim::Profile& p = v.work.profile;
    return p.contacts + p.walls + p.neighborList + p.integrate;
  };
  auto whole = [](const Variant& v) { return v.seconds; };

  struct Comparison {
    std::string name, stageName;
    std::unique_ptr<Variant> fast, slow;
    StageTime stage;
  };
  std::vector<Comparison> list;
  list.push_back({"vacuum/gas", "whole step", makeVariant("gas stages skipped", gas, o.threads, noGas),
                  makeVariant("gas", gas, o.threads), whole});
  list.push_back({"mu0/friction", "DEM stages",
                  makeVariant("mu = 0", gas, o.threads, [&](sim::Model& m) { noGas(m), frictionless(m); }),
                  makeVariant("mu = 0.1", gas, o.threads, noGas), dem});
  list.push_back({"mu0-skip/mu0-history", "DEM stages",
                  makeVariant("mu = 0, no history", gas, o.threads, [&](sim::Model& m) { noGas(m), frictionless(m); }),
                  makeVariant("mu = 0, history kept", gas, o.threads,
                              [&](sim::Model& m) { noGas(m), frictionless(m), m.tangentialHistory = true; }),
                  dem});
  list.push_back({"2D-gas/3D-gas", "gas + void fraction + drag", makeVariant("2-D gas", gas, o.threads),
                  makeVariant("3-D gas path", gas, o.threads, [](sim::Model& m) { m.gas.planarWhenOneCellDeep = false; }),
                  dragAndGas});
  list.push_back({"no-frames/frames", "whole step", makeVariant("no frames", gas, o.threads),
                  makeVariant("frames", gas, o.threads), whole});
  {
    Variant& f = *list.back().slow;
    const int W = z == BenchSize::Tiny ? 320 : 1280, H = z == BenchSize::Tiny ? 180 : 720;
    f.recorder = std::make_unique<FrameRecorder>(W, H);
    f.frameInterval = 0.01;  // 100 frames per simulated second
    f.nextFrame = f.state.time;
  }
  // interleaved: every round runs one chunk of each variant, alternating which goes first
  for (int r = 0; r < rounds; ++r)
    for (Comparison& c : list) {
      Variant* order[2] = {c.fast.get(), c.slow.get()};
      if (r % 2) std::swap(order[0], order[1]);
      for (Variant* v : order) runChunk(*v, chunk);
    }

  BenchTable t{"skipping", {"comparison", "particles", "particle_steps", "fast_particle_steps_per_s",
                            "slow_particle_steps_per_s", "speedup", "fast_cpu_s", "slow_cpu_s", "cpu_speedup",
                            "fast_stage_s", "slow_stage_s", "stage_speedup"}, {}};
  render::PlotPanel bars{"Speed-ups, CPU time (same run, interleaved)", "comparison", "speed-up (whole step)", false, false, {}};
  render::PlotPanel stageBars{"Speed-up of the stages concerned (wall)", "comparison", "speed-up (stage)", false, false, {}};
  int index = 0;
  for (const Comparison& c : list) {
    const double n = c.fast->state.nParticles;
    const double fastRate = c.fast->steps * n / c.fast->seconds, slowRate = c.slow->steps * n / c.slow->seconds;
    const double fs = c.stage(*c.fast), ss = c.stage(*c.slow);
    const double cpuRatio = c.slow->cpu / c.fast->cpu;
    t.add(c.name, {n, double(c.fast->steps), fastRate, slowRate, fastRate / slowRate, c.fast->cpu, c.slow->cpu, cpuRatio,
                   fs, ss, ss / fs});
    std::printf("  %-22s %s vs %s: %.3f x wall, %.3f x CPU (stage: %s, %.3f x)%s\n", c.name.c_str(), c.fast->name.c_str(),
                c.slow->name.c_str(), fastRate / slowRate, cpuRatio, c.stageName.c_str(), ss / fs,
                c.slow->frameInterval > 0 ? " [frames: 1280x720 OSMesa, 100 per simulated second]" : "");
    for (const Variant* v : {c.fast.get(), c.slow.get()}) {
      const sim::Profile& p = v->work.profile;
      std::printf("      %-22s %.3f s: neighbor %.3f, body %.3f, contacts %.3f, walls %.3f, integrate %.3f, drag %.3f, "
                  "void fraction %.3f, gas %.3f, check %.3f, frames %.3f\n", v->name.c_str(), v->seconds, p.neighborList,
                  p.bodyForces, p.contacts, p.walls, p.integrate, p.drag, p.voidFraction, p.gas, p.check, v->frameSeconds);
    }
    for (auto [panel, value] : {std::pair{&bars, cpuRatio}, std::pair{&stageBars, ss / fs}}) {
      render::PlotSeries b = series(c.name, {double(index + 1)}, {value}, index);
      b.bars = true;
      b.line = b.markers = false;
      panel->series.push_back(b);
    }
    ++index;
  }
  writeTable(o, t);
  writePlot(o, "skipping", {bars, stageBars}, 2);
}

}  // namespace vibrobed::app
