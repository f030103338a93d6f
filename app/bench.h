// `vibrobed bench`: the sub-benchmarks of issue 7 (accuracy against cost for each knob, throughput,
// skipped stages). Each prints a table and writes NAME.csv and NAME.png into the output folder.
#pragma once
#include <string>
#include <vector>

#include "render/plot.h"
#include "sim/profile.h"

namespace vibrobed::app {

// Tiny: seconds, for the default test suite; Quick: the CI set (all of them under two minutes
// on a quiet 2-core machine); Full: the figures of docs/benchmarks.md.
enum class BenchSize { Tiny, Quick, Full };

struct BenchOptions {
  BenchSize size = BenchSize::Full;
  std::string out = "bench-out";   // folder for the CSV and PNG files
  int threads = 2;                 // the largest thread count used
  double stiffnessTime = -1;       // bench stiffness: simulated time after settling [s] (< 0: by size)
};

// One result table: printed, and written as CSV (column 0 may be text, all others are numbers).
struct BenchTable {
  std::string name;                          // file stem
  std::vector<std::string> columns;          // CSV header
  std::vector<std::vector<std::string>> rows;
  void add(const std::string& key, const std::vector<double>& values);  // key = column 0
  void add(const std::vector<double>& values);                          // all numeric
};

// Prints the table to stdout and writes DIR/name.csv.
void writeTable(const BenchOptions& o, const BenchTable& t);
// Writes DIR/name.png (panels in rows of `columns`) and says so on stdout.
void writePlot(const BenchOptions& o, const std::string& name, const std::vector<render::PlotPanel>& panels,
               int columns = 3);
std::string sizeName(BenchSize s);
double secondsSince(double start);  // steady clock [s]; secondsSince(0) = now
// a series for a plot from two columns of values
render::PlotSeries series(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
                          int colorIndex);

void benchAccuracy(const BenchOptions& o);    // app/bench_physics.cpp
void benchStiffness(const BenchOptions& o);   // app/bench_physics.cpp
void benchGas(const BenchOptions& o);         // app/bench_physics.cpp
void benchPiv(const BenchOptions& o);         // app/bench_physics.cpp
void benchThroughput(const BenchOptions& o);  // app/bench_throughput.cpp
void benchSkipping(const BenchOptions& o);    // app/bench_throughput.cpp

// The chapter-3 bed (glass d = 2.473 mm, k_n = 20000 N/m, mu = 0.1; 20,000 particles in a
// 145 x 15 x 400 mm box) with `particles` spheres in a box `width` wide, settled for settleTime,
// then `steps` timed steps per thread count, static and/or vibrated (A = 2.5 mm, f = 30 Hz).
struct DemTiming {
  std::string phase;  // "static" | "vibrated"
  int threads = 0, particles = 0, steps = 0;
  double seconds = 0, rate = 0;  // wall [s], particle-steps/s
  double cpuSeconds = 0;         // CPU time of the process (all threads) [s]: on a loaded machine
                                 // the 1-thread rate per CPU second does not depend on the load
  double contactsPerParticle = 0;  // neighbor entries per particle at the end [-]
  sim::Profile profile;
};
std::vector<DemTiming> timeChapter3Bed(int particles, double width, double settleTime, int steps,
                                       const std::vector<int>& threads, const std::vector<std::string>& phases);

// every sub-benchmark in the order above; returns the names run
std::vector<std::string> benchNames();
void runBench(const std::string& name, const BenchOptions& o);  // throws UsageError for unknown names

}  // namespace vibrobed::app
