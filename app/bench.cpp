// `vibrobed bench dem`: throughput of the chapter-3 bed (20,000 glass spheres d = 2.473 mm,
// k_n = 20000 N/m) settled, then vibrated at A = 2.5 mm, f = 30 Hz; particle-steps/s per thread count.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "app/commands.h"
#include "sim/scene/compile_scene.h"
#include "sim/step.h"

namespace vibrobed::app {

namespace {

struct BenchOptions {
  int steps = 20000;
  int particles = 20000;
  double settleTime = 0.5;
  std::vector<int> threads{1, 2};
  std::string csv;
};

std::string chapter3Bed(int particles) {
  std::ostringstream s;
  s << R"(
[scene]
name = "bench-dem chapter-3 bed"
[box]
size = [0.145, 0.015, 0.400]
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

double timeSteps(const sim::Model& model, sim::State& state, sim::Workspace& work, int steps) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) sim::step(model, state, work);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int runDemBench(const BenchOptions& o) {
  sim::Compiled base = sim::compileScene(sim::parseScene(chapter3Bed(o.particles), "bench-dem"));
  sim::Model model = base.model;
  // settle once (not timed) with 2 threads, then time each phase per thread count from that state
  sim::State settled = base.state;
  sim::Workspace work;
  sim::prepareWorkspace(model, settled, work, *std::max_element(o.threads.begin(), o.threads.end()));
  const int settleSteps = static_cast<int>(o.settleTime / model.particleTimeStep);
  std::fprintf(stderr, "bench dem: %d particles, dt = %.4g s, settling %d steps...\n", settled.nParticles,
               model.particleTimeStep, settleSteps);
  timeSteps(model, settled, work, settleSteps);
  std::vector<std::string> rows;
  std::printf("%-9s %7s %9s %7s %9s %14s\n", "phase", "threads", "particles", "steps", "seconds", "particle-steps/s");
  for (const char* phase : {"static", "vibrated"}) {
    sim::Model m = model;
    if (std::string(phase) == "vibrated") {
      m.vibration.amplitude = 2.5e-3;
      m.vibration.frequency = 30;
      m.vibration.startTime = settled.time;
    }
    for (int threads : o.threads) {
      sim::State st = settled;
      sim::Workspace w;
      sim::prepareWorkspace(m, st, w, threads);
      if (std::string(phase) == "vibrated") timeSteps(m, st, w, o.steps / 4);  // reach the vibrated regime
      w.profile.reset();
      const double sec = timeSteps(m, st, w, o.steps);
      const sim::Profile& p = w.profile;
      std::fprintf(stderr, "  profile [s]: neighbor %.3f (%lld builds), body %.3f, contacts %.3f, walls %.3f, integrate %.3f, check %.3f\n",
                   p.neighborList, p.rebuilds, p.bodyForces, p.contacts, p.walls, p.integrate, p.check);
      const double rate = static_cast<double>(o.steps) * st.nParticles / sec;
      std::printf("%-9s %7d %9d %7d %9.3f %14.4g\n", phase, threads, st.nParticles, o.steps, sec, rate);
      std::ostringstream row;
      row << phase << "," << threads << "," << st.nParticles << "," << o.steps << "," << sec << "," << rate;
      rows.push_back(row.str());
    }
  }
  if (!o.csv.empty()) {
    std::ofstream f(o.csv);
    f << "phase,threads,particles,steps,seconds,particle_steps_per_s\n";
    for (const auto& r : rows) f << r << "\n";
  }
  return 0;
}

}  // namespace

void registerBenchCommand(CLI::App& root, int& exitCode) {
  CLI::App* bench = root.add_subcommand("bench", "Benchmarks");
  bench->require_subcommand(1);
  auto o = std::make_shared<BenchOptions>();
  CLI::App* dem = bench->add_subcommand("dem", "DEM throughput on the chapter-3 bed (static and vibrated)");
  dem->add_option("--steps", o->steps, "Timed steps per phase")->check(CLI::Range(1, 100000000));
  dem->add_option("--particles", o->particles, "Particles")->check(CLI::Range(100, 10000000));
  dem->add_option("--settle-time", o->settleTime, "Settling before timing [s]");
  dem->add_option("--threads", o->threads, "Thread counts to time")->delimiter(',');
  dem->add_option("--csv", o->csv, "Write phase,threads,particles,steps,seconds,particle_steps_per_s");
  dem->callback([o, &exitCode]() { exitCode = runDemBench(*o); });
}

}  // namespace vibrobed::app
