// Scene analyses of `vibrobed run` beside the segregation one: the time-averaged particle velocity
// field (thesis ch. 3 convection strength, ch. 5 RMS, eq. 5.2) and the intruder impact (ch. 6).
#pragma once
#include <string>
#include <vector>

#include "app/run_output.h"
#include "sim/analysis/particle_field.h"
#include "sim/analysis/void_collapse.h"
#include "sim/model.h"
#include "sim/state.h"

namespace vibrobed::app {

// [analysis] velocity_field = "phase-locked": the displacement over 1/f of the particles in each
// window (eqs. 3.4-3.5) at the same phase of every cycle from field_start; "sampled": the mean
// particle velocity per window every field_interval (§5.6.2). Both averaged over time (§3.4.2).
class FieldAnalysis {
 public:
  explicit FieldAnalysis(const sim::Model& model);
  bool enabled() const { return enabled_; }
  void afterStep(const sim::Model& model, const sim::State& state);
  // velocity_field.csv, flux_field.csv, histogram_vx.csv, histogram_vz.csv; summary keys
  // convection_vz_p10 / _p90 / convection_strength (table 3.1), field_rms / flux_rms (eq. 5.2),
  // and field_rms_noise: the RMS over the analysed windows of half the difference between the
  // fields of the first and the second half of the samples, the sampling noise of the average;
  // field_rms_error / field_rms_debiased: the jackknife error of field_rms and its bias-corrected
  // value over 8 groups of consecutive samples (sim::jackknifeRms), and field_rms_error_blocking
  // the error over 4, 8 and 16 groups.
  void write(const sim::Model& model, const std::string& dir, JsonObject& summary) const;
  // The windows analysed: in [field_z_min, field_z_max] and holding at least a quarter of the
  // fullest window's mean particle count (the bed, not the dilute top or the freeboard).
  std::vector<uint8_t> analysedWindows(const sim::Model& model) const;
  const sim::FieldAverage& velocity() const { return velocity_; }
  void save(sim::ArchiveWriter& out) const;  // checkpoint (app/checkpoint_file.h)
  void load(sim::ArchiveReader& in);

 private:
  void capture(const sim::Model& model, const sim::State& state);
  bool enabled_ = false;
  double next_ = 0, spacing_ = 0, tolerance_ = 0;
  sim::PixelMapping mapping_;
  sim::PivField grid_;
  sim::ParticleSnapshot previous_;
  bool havePrevious_ = false;
  sim::FieldAverage velocity_, flux_;
  void addBlock(const sim::VelocityGrid& v);  // one velocity sample: into velocity_ and the blocks
  // the velocity samples in consecutive blocks of blockSize_ samples (at most kMaxBlocks; when
  // full, neighbours merge and the size doubles), to split the samples into halves at the end
  static constexpr size_t kMaxBlocks = 32;
  static constexpr int kJackknifeGroups = 8;  // field_rms_error (sim::jackknifeRms)
  std::vector<sim::FieldAverage> blocks_;
  int blockSize_ = 1;
};

// With an [intruder]: its trajectory every output interval from the release (trajectory.csv), the
// void above it in the column of bins along its path and the collapse depth z_c and time.
class ImpactAnalysis {
 public:
  explicit ImpactAnalysis(const sim::Model& model);
  bool enabled() const { return enabled_; }
  void afterStep(const sim::Model& model, const sim::State& state);
  void write(const sim::Model& model, const std::string& dir, JsonObject& summary) const;
  const sim::VoidCollapseTracker* tracker() const { return tracker_.empty() ? nullptr : &tracker_.front(); }
  void save(sim::ArchiveWriter& out) const;  // checkpoint (app/checkpoint_file.h)
  void load(sim::ArchiveReader& in);

 private:
  bool enabled_ = false;
  double next_ = 0, bin_ = 0, surface_ = 0, threshold_ = 0, speed_ = 0;
  double bedRms_ = 0, bedRmsLimit_ = 0;  // [m/s] the bed's RMS velocity at the release, and 0.1 sqrt(g d)
  std::vector<sim::VoidCollapseTracker> tracker_;  // one, made at the release
  std::string csv_;
  int rows_ = 0;
};

}  // namespace vibrobed::app
