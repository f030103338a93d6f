// `vibrobed run SCENE --piv`: phase-locked PIV camera images every 1/f, PIV on consecutive pairs and
// the particle-average fields of the same cycles (thesis §3.2-3.4, eqs. 3.4-3.5, §5.4), written to
// <out>/piv/ at the end of the run.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "render/piv_camera.h"
#include "sim/analysis/particle_field.h"
#include "sim/analysis/piv.h"
#include "sim/model.h"
#include "sim/state.h"

namespace vibrobed::app {

struct PivRunOptions {
  bool enabled = false;         // --piv
  int cycles = 10;              // --piv-cycles: image pairs (the last N vibration cycles of the run)
  int window = 32;              // --piv-window [px]
  double overlap = 0.75;        // --piv-overlap
  int passes = 2;               // --piv-passes
  std::string shift = "integer";  // --piv-shift: integer | subpixel | deform (sim::WindowShift)
  std::string peak = "gaussian";  // --piv-peak: gaussian | centroid (sim::PeakFit)
  double centroidRadius = 2.5;    // --piv-centroid-radius [px]
  double phaseDegrees = 0;      // --piv-phase
  bool labFrame = false;        // --piv-lab-frame
  render::PivCameraOptions camera;  // --piv-px-per-d, --piv-dark-fraction
  std::vector<double> heights;  // --piv-profile-heights [m]; default 4 heights through the bed
};

void addPivRunOptions(CLI::App& command, PivRunOptions& options);

class PivOutput {
 public:
  // Fixes the capture times (the last cycles + 1 phase-locked instants up to model.endTime) and
  // opens the OSMesa context up front; throws std::runtime_error when the run is too short.
  PivOutput(const PivRunOptions& options, const sim::Model& model, double startTime, std::string outputDir);
  ~PivOutput();
  bool enabled() const { return options_.enabled; }
  bool wantsCaptureAt(double t) const { return enabled() && next_ < int(times_.size()) && t >= times_[next_] - tolerance_; }
  void capture(const sim::Model& model, const sim::State& state);
  // Writes the averaged fields, differences, histograms, profiles, pictures and piv/summary.json.
  void finish(const sim::Model& model);
  double rmsDifference() const { return rmsDifference_; }

 private:
  PivRunOptions options_;
  sim::PivOptions piv_;
  std::string dir_;
  std::vector<double> times_;
  int next_ = 0;
  double tolerance_ = 1e-12;
  std::unique_ptr<render::PivImager> imager_;
  sim::GreyImage previousImage_, lastImage_;
  sim::ParticleSnapshot previous_;
  sim::PivField grid_, lastField_;
  std::vector<sim::PivField> fields_;
  std::vector<double> pairTimes_;      // [s] Δt of each pair
  sim::FieldAverage pivHalf_[2], frontHalf_[2];  // PIV and front layer: first and second half of the pairs
  sim::FieldAverage depth_, visible_, flux_;
  double pivSeconds_ = 0, renderSeconds_ = 0, rmsDifference_ = 0;
};

}  // namespace vibrobed::app
