// `vibrobed bench [NAME|all] [--quick] [--out DIR]` and `vibrobed bench dem`: registration, the
// shared table/CSV/plot output, and the DEM throughput of the chapter-3 bed (issue 2).
#include "app/bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "app/commands.h"

namespace vibrobed::app {

namespace {

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

struct DemOptions {
  int steps = 20000;
  int particles = 20000;
  double settleTime = 0.5;
  double width = 0.145;  // box width [m]
  std::vector<int> threads{1, 2};
  std::string csv;
};

int runDemBench(const DemOptions& o) {
  std::printf("%-9s %7s %9s %7s %9s %14s\n", "phase", "threads", "particles", "steps", "seconds", "particle-steps/s");
  std::vector<std::string> rows;
  for (const DemTiming& t : timeChapter3Bed(o.particles, o.width, o.settleTime, o.steps, o.threads, {"static", "vibrated"})) {
    const sim::Profile& p = t.profile;
    std::fprintf(stderr, "  profile [s]: neighbor %.3f (%lld builds), body %.3f, contacts %.3f, walls %.3f, integrate %.3f, "
                 "check %.3f; CPU %.3f s (%.4g particle-steps per CPU s)\n", p.neighborList, p.rebuilds, p.bodyForces,
                 p.contacts, p.walls, p.integrate, p.check, t.cpuSeconds, double(t.steps) * t.particles / t.cpuSeconds);
    std::printf("%-9s %7d %9d %7d %9.3f %14.4g\n", t.phase.c_str(), t.threads, t.particles, t.steps, t.seconds, t.rate);
    std::ostringstream row;
    row << t.phase << "," << t.threads << "," << t.particles << "," << t.steps << "," << t.seconds << "," << t.rate;
    rows.push_back(row.str());
  }
  if (!o.csv.empty()) {
    std::ofstream f(o.csv);
    f << "phase,threads,particles,steps,seconds,particle_steps_per_s\n";
    for (const auto& r : rows) f << r << "\n";
  }
  return 0;
}

}  // namespace

void BenchTable::add(const std::string& key, const std::vector<double>& values) {
  std::vector<std::string> row{key};
  for (double v : values) row.push_back(number(v));
  rows.push_back(row);
}

void BenchTable::add(const std::vector<double>& values) {
  std::vector<std::string> row;
  for (double v : values) row.push_back(number(v));
  rows.push_back(row);
}

void writeTable(const BenchOptions& o, const BenchTable& t) {
  std::vector<size_t> width(t.columns.size());
  for (size_t c = 0; c < t.columns.size(); ++c) {
    width[c] = t.columns[c].size();
    for (const auto& r : t.rows) width[c] = std::max(width[c], c < r.size() ? r[c].size() : 0);
  }
  std::printf("\n%s\n", t.name.c_str());
  for (size_t c = 0; c < t.columns.size(); ++c) std::printf("%*s ", int(width[c]), t.columns[c].c_str());
  std::printf("\n");
  for (const auto& r : t.rows) {
    for (size_t c = 0; c < r.size(); ++c) std::printf("%*s ", int(width[c]), r[c].c_str());
    std::printf("\n");
  }
  std::filesystem::create_directories(o.out);
  const std::string path = (std::filesystem::path(o.out) / (t.name + ".csv")).string();
  std::ofstream f(path);
  for (size_t c = 0; c < t.columns.size(); ++c) f << (c ? "," : "") << t.columns[c];
  f << "\n";
  for (const auto& r : t.rows) {
    for (size_t c = 0; c < r.size(); ++c) f << (c ? "," : "") << r[c];
    f << "\n";
  }
  if (!f) throw std::runtime_error("cannot write " + path);
  std::printf("  -> %s\n", path.c_str());
  std::fflush(stdout);
}

void writePlot(const BenchOptions& o, const std::string& name, const std::vector<render::PlotPanel>& panels, int columns) {
  std::filesystem::create_directories(o.out);
  const std::string path = (std::filesystem::path(o.out) / (name + ".png")).string();
  render::writePlotPng(path, panels, 480, 360, columns);
  std::printf("  -> %s\n", path.c_str());
  std::fflush(stdout);
}

std::string sizeName(BenchSize s) { return s == BenchSize::Tiny ? "tiny" : s == BenchSize::Quick ? "quick" : "full"; }

double secondsSince(double start) {
  const double now = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  return now - start;
}

render::PlotSeries series(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
                          int colorIndex) {
  render::PlotSeries s;
  s.name = name;
  s.x = x;
  s.y = y;
  s.color = render::plotColor(colorIndex);
  return s;
}

std::vector<std::string> benchNames() { return {"accuracy", "stiffness", "gas", "piv", "throughput", "skipping"}; }

void runBench(const std::string& name, const BenchOptions& o) {
  const double t0 = secondsSince(0);
  std::printf("== bench %s (%s) ==\n", name.c_str(), sizeName(o.size).c_str());
  std::fflush(stdout);
  if (name == "accuracy") benchAccuracy(o);
  else if (name == "stiffness") benchStiffness(o);
  else if (name == "gas") benchGas(o);
  else if (name == "piv") benchPiv(o);
  else if (name == "throughput") benchThroughput(o);
  else if (name == "skipping") benchSkipping(o);
  else throw UsageError("unknown benchmark '" + name + "'");
  std::printf("== bench %s: %.1f s ==\n\n", name.c_str(), secondsSince(t0));
  std::fflush(stdout);
}

void registerBenchCommand(CLI::App& root, int& exitCode) {
  CLI::App* bench = root.add_subcommand(
      "bench", "Benchmarks: accuracy against cost, throughput, skipped stages (tables, CSV, PNG plots)");
  bench->require_subcommand(0, 1);
  auto o = std::make_shared<BenchOptions>();
  auto quick = std::make_shared<bool>(false), tiny = std::make_shared<bool>(false);
  bench->add_flag("--quick", *quick, "The reduced set (CI; under two minutes on a quiet 2-core machine)");
  bench->add_flag("--tiny", *tiny, "The smallest sizes (the default test suite; seconds)");
  bench->add_option("--out", o->out, "Folder for the CSV tables and PNG plots")->capture_default_str();
  bench->add_option("--threads", o->threads, "Largest thread count used")->check(CLI::Range(1, 256))->capture_default_str();
  bench->add_option("--stiffness-time", o->stiffnessTime, "bench stiffness: simulated time after settling [s]");
  auto prepare = [o, quick, tiny]() {
    o->size = *tiny ? BenchSize::Tiny : *quick ? BenchSize::Quick : BenchSize::Full;
    return *o;
  };
  auto addSuite = [&](const std::string& name, const std::string& help) {
    CLI::App* sub = bench->add_subcommand(name, help);
    sub->fallthrough();
    sub->callback([name, prepare, &exitCode]() {
      const BenchOptions opts = prepare();
      if (name == "all")
        for (const std::string& n : benchNames()) runBench(n, opts);
      else
        runBench(name, opts);
      exitCode = 0;
    });
  };
  addSuite("accuracy", "Restitution error |e - e_n| and wall time vs K_N, first-order vs velocity Verlet (C1 pair)");
  addSuite("stiffness", "S1-small h_rel(t) and wall time for k_n = 20, 200, 2000 N/m");
  addSuite("gas", "G1 and P1 errors vs DT and grid spacing, with wall time");
  addSuite("piv", "PIV RMS error and windows/s vs window size (synthetic images)");
  addSuite("throughput", "Particle-steps/s (chapter-3 bed, S1; 1 and 2 threads; N = 5k...80k), gas cells/s, frames/s");
  addSuite("skipping", "Measured speed-ups of skipped stages: vacuum/gas, mu = 0/friction, 2-D/3-D gas, frames");
  addSuite("all", "Every sub-benchmark above (the default)");
  bench->callback([bench, prepare, &exitCode]() {
    if (!bench->get_subcommands().empty()) return;
    const BenchOptions opts = prepare();
    for (const std::string& n : benchNames()) runBench(n, opts);
    exitCode = 0;
  });

  auto d = std::make_shared<DemOptions>();
  CLI::App* dem = bench->add_subcommand("dem", "DEM throughput on the chapter-3 bed (static and vibrated)");
  dem->add_option("--steps", d->steps, "Timed steps per phase")->check(CLI::Range(1, 100000000));
  dem->add_option("--particles", d->particles, "Particles")->check(CLI::Range(100, 10000000));
  dem->add_option("--settle-time", d->settleTime, "Settling before timing [s]");
  dem->add_option("--width", d->width, "Box width [m] (0.145 = chapter 3; widen with the count to keep the bed height)")
      ->check(CLI::Range(0.01, 100.0));
  dem->add_option("--threads", d->threads, "Thread counts to time")->delimiter(',');
  dem->add_option("--csv", d->csv, "Write phase,threads,particles,steps,seconds,particle_steps_per_s");
  dem->callback([d, &exitCode]() { exitCode = runDemBench(*d); });
}

}  // namespace vibrobed::app
