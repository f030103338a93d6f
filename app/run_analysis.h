// The segregation analysis of `vibrobed run` (thesis ch. 4): samples the bed over vibration
// cycles while it runs, then writes profile.csv, cycle.csv and the classification to summary.json.
#pragma once
#include <string>

#include "app/run_output.h"
#include "sim/analysis/cycle_average.h"
#include "sim/model.h"
#include "sim/state.h"

namespace vibrobed::app {

class RunAnalysis {
 public:
  explicit RunAnalysis(const sim::Model& model, int profileBins = 20, int phaseBins = 20);
  // Cheap between samples: samples gap, phi and h_rel every period / (4 phase bins), from the
  // second vibration cycle on (the first is a transient).
  void afterStep(const sim::Model& model, const sim::State& state);
  // DIR/profile.csv and DIR/cycle.csv; classification, intensity and vibration parameters to summary.
  void write(const sim::Model& model, const sim::State& state, const std::string& dir, JsonObject& summary) const;
  void save(sim::ArchiveWriter& out) const;  // checkpoint (app/checkpoint_file.h)
  void load(sim::ArchiveReader& in);

 private:
  int profileBins_;
  double sampleInterval_ = 0;  // [s]; 0: no vibration, no cycle samples
  double nextSample_ = 0;      // [s]
  sim::CycleAccumulator cycle_;
};

}  // namespace vibrobed::app
