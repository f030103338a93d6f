// Velocity-field analysis (thesis §3.4.2 table 3.1, §5.6.2 eq. 5.2) and impact analysis (§6.4,
// table 6.2) of `vibrobed run`, sampled while the run goes and written at its end.
#include "app/scene_analysis.h"
#include "app/headless_run.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

#include "sim/analysis/velocity_field.h"
#include "sim/dem/intruder.h"

namespace vibrobed::app {

namespace {

constexpr int kWindowPixels = 32;  // the window grid of the PIV code, 32 px per window side

std::string row(const char* fmt, std::initializer_list<double> values) {
  std::string out;
  char buf[48];
  for (double v : values) {
    std::snprintf(buf, sizeof buf, fmt, v);
    out += (out.empty() ? "" : ",") + std::string(buf);
  }
  return out + "\n";
}

// {"4": e, "8": e, ...}: the error with each of these numbers of groups that the blocks allow;
// errorFor(g) returns the groups it got and the error
template <class ErrorFor>
std::string blockingJson(std::initializer_list<int> groups, ErrorFor errorFor) {
  std::string out = "{";
  for (int g : groups) {
    const auto [got, error] = errorFor(g);
    if (got != g) continue;
    char item[64];
    std::snprintf(item, sizeof item, "%s\"%d\": %.6g", out.size() > 1 ? ", " : "", g, error);
    out += item;
  }
  return out + "}";
}

}  // namespace

FieldAnalysis::FieldAnalysis(const sim::Model& model) {
  const sim::AnalysisSettings& a = model.analysis;
  if (a.field == sim::FieldMode::None) return;
  enabled_ = true;
  mapping_.pixelsPerMeter = kWindowPixels / a.fieldWindow;
  mapping_.width = int(std::ceil(model.box.size.x * mapping_.pixelsPerMeter - 1e-6));
  mapping_.height = int(std::ceil(model.box.size.z * mapping_.pixelsPerMeter - 1e-6));
  mapping_.xLeft = 0;
  mapping_.zTop = mapping_.height / mapping_.pixelsPerMeter;
  sim::PivOptions o;
  o.windowSize = kWindowPixels;
  o.overlap = a.fieldOverlap;
  grid_ = sim::pivWindowGrid(mapping_.width, mapping_.height, o);
  tolerance_ = 0.5 * model.particleTimeStep;
  if (a.field == sim::FieldMode::PhaseLocked) {
    // the same phase every cycle: t = start + k / f, the first one at or after field_start
    spacing_ = 1.0 / model.vibration.frequency;
    const double t0 = model.vibration.startTime;
    next_ = t0 + std::ceil((std::max(a.fieldStart, t0) - t0) / spacing_ - 1e-9) * spacing_;
  } else {
    spacing_ = a.fieldInterval;
    next_ = a.fieldStart;
  }
}

void FieldAnalysis::afterStep(const sim::Model& model, const sim::State& state) {
  if (!enabled_ || state.time < next_ - tolerance_) return;
  capture(model, state);
  next_ += spacing_;
}

void FieldAnalysis::addBlock(const sim::VelocityGrid& v) {
  velocity_.add(v);
  if (blocks_.empty() || blocks_.back().fields() >= blockSize_) {
    if (blocks_.size() == kMaxBlocks) {
      for (size_t k = 0; k < kMaxBlocks / 2; ++k) {
        blocks_[k] = blocks_[2 * k];
        blocks_[k].merge(blocks_[2 * k + 1]);
      }
      blocks_.resize(kMaxBlocks / 2);
      blockSize_ *= 2;
    }
    blocks_.emplace_back();
  }
  blocks_.back().add(v);
}

void FieldAnalysis::capture(const sim::Model& model, const sim::State& state) {
  const sim::ParticleLayer layer = model.analysis.frontLayer ? sim::ParticleLayer::Front : sim::ParticleLayer::Depth;
  sim::ParticleSnapshot now = sim::takeSnapshot(state);
  if (model.analysis.field == sim::FieldMode::Sampled) {
    // instantaneous velocities: the displacement over 1 s at the current velocity (box frame)
    sim::ParticleSnapshot ahead = now;
    ahead.time += 1.0;
    for (int i = 0; i < state.nParticles; ++i)
      if (state.invMass[i] > 0) ahead.position[state.id[i]] += state.velocity[i];
    addBlock(sim::particleField(model, now, ahead, mapping_, grid_, layer, false, sim::WindowChoice::AtFirst));
    flux_.add(sim::particleField(model, now, ahead, mapping_, grid_, layer, true, sim::WindowChoice::AtFirst));
    return;
  }
  if (havePrevious_) {
    addBlock(sim::particleField(model, previous_, now, mapping_, grid_, layer));
    flux_.add(sim::particleField(model, previous_, now, mapping_, grid_, layer, true));
  }
  previous_ = std::move(now);
  havePrevious_ = true;
}

std::vector<uint8_t> FieldAnalysis::analysedWindows(const sim::Model& model) const {
  const sim::VelocityGrid v = velocity_.mean();
  const std::vector<double> particles = velocity_.meanWeight();
  const double full = particles.empty() ? 0.0 : *std::max_element(particles.begin(), particles.end());
  const double zMax = model.analysis.fieldZMax > 0 ? model.analysis.fieldZMax : model.box.size.z;
  std::vector<uint8_t> mask(v.size(), 0);
  for (size_t k = 0; k < v.size(); ++k)
    mask[k] = v.valid[k] && full > 0 && particles[k] >= 0.25 * full && v.z[k] >= model.analysis.fieldZMin && v.z[k] <= zMax;
  return mask;
}

void FieldAnalysis::write(const sim::Model& model, const std::string& dir, JsonObject& summary) const {
  if (!enabled_) return;
  sim::VelocityGrid v = velocity_.mean(), f = flux_.mean();
  const std::vector<uint8_t> mask = analysedWindows(model);
  v.valid = mask;
  f.valid = mask;
  sim::writeVelocityGridCsv(dir + "/velocity_field.csv", v);
  sim::writeVelocityGridCsv(dir + "/flux_field.csv", f);
  const sim::CumulativeHistogram hx = sim::cumulativeHistogram(v.vx, 40, &mask);
  const sim::CumulativeHistogram hz = sim::cumulativeHistogram(v.vz, 40, &mask);
  sim::writeHistogramCsv(dir + "/histogram_vx.csv", hx);
  sim::writeHistogramCsv(dir + "/histogram_vz.csv", hz);
  int windows = 0;
  for (uint8_t m : mask) windows += m;
  summary.add("field_mode", model.analysis.field == sim::FieldMode::PhaseLocked ? "phase-locked" : "sampled");
  summary.add("field_samples", velocity_.fields());
  summary.add("field_windows", windows);
  summary.add("convection_vx_p10", hx.p10);
  summary.add("convection_vx_p90", hx.p90);
  summary.add("convection_vz_p10", hz.p10);
  summary.add("convection_vz_p90", hz.p90);
  summary.add("convection_strength", hz.p90 - hz.p10);  // table 3.1: the 10-90 % range of v_z
  // its error: a percentile range, so the delete-half jackknife over the same groups
  const sim::SubsampleError rangeError = sim::deleteHalfJackknife(blocks_, mask, kJackknifeGroups, sim::vzRange);
  if (rangeError.groups == kJackknifeGroups) {
    summary.add("convection_strength_error", rangeError.error);
    // 4 and 8 groups: 16 would take C(16, 8) = 12,870 halves, a minute at the end of a run on a
    // 40,000-window grid (70 halves take half a second there)
    summary.addRaw("convection_strength_error_blocking", blockingJson({kJackknifeGroups / 2, kJackknifeGroups}, [&](int g) {
                     const sim::SubsampleError e =
                         g == kJackknifeGroups ? rangeError : sim::deleteHalfJackknife(blocks_, mask, g, sim::vzRange);
                     return std::pair{e.groups, e.error};
                   }));
  } else {
    summary.addRaw("convection_strength_error", "null");
  }
  summary.add("field_rms", sim::spatialRms(v.vx, v.vz, &mask));  // eq. 5.2
  summary.add("flux_rms", sim::spatialRms(f.vx, f.vz, &mask));
  // split halves: the two half-time averages differ by twice the sampling noise of the whole one
  double noise = -1;
  sim::FieldAverage halves[2];  // the blocks up to the one nearest the middle sample, the rest
  for (const sim::FieldAverage& block : blocks_) {
    const int before = halves[0].fields();
    const bool first = std::abs(before + block.fields() - 0.5 * velocity_.fields()) <
                       std::abs(before - 0.5 * velocity_.fields());
    halves[first && halves[1].fields() == 0 ? 0 : 1].merge(block);
  }
  if (halves[0].fields() > 0 && halves[1].fields() > 0) {
    const sim::VelocityGrid a = halves[0].mean(), b = halves[1].mean();
    std::vector<uint8_t> both = mask;
    for (size_t k = 0; k < both.size(); ++k) both[k] = both[k] && a.valid[k] && b.valid[k];
    noise = sim::splitHalfNoise(a, b, both);
    summary.add("field_rms_first_half", sim::spatialRms(a.vx, a.vz, &both));
    summary.add("field_rms_second_half", sim::spatialRms(b.vx, b.vz, &both));
  }
  if (noise >= 0)
    summary.add("field_rms_noise", noise);
  else
    summary.addRaw("field_rms_noise", "null");
  // the error of field_rms itself (a scalar over many windows, far below the per-window noise):
  // jackknife over kJackknifeGroups runs of blocks; 4 and 16 groups beside it show whether the
  // groups are long enough to be independent (the error stops growing with the group length)
  const sim::JackknifeRms jack = sim::jackknifeRms(blocks_, mask, kJackknifeGroups);
  if (jack.groups == kJackknifeGroups) {
    summary.add("field_rms_error", jack.error);
    summary.add("field_rms_debiased", jack.debiased);
    summary.add("field_rms_error_groups", jack.groups);
    summary.addRaw("field_rms_error_blocking", blockingJson({kJackknifeGroups / 2, kJackknifeGroups, 2 * kJackknifeGroups}, [&](int g) {
                     const sim::JackknifeRms j = g == kJackknifeGroups ? jack : sim::jackknifeRms(blocks_, mask, g);
                     return std::pair{j.groups, j.error};
                   }));
  } else {
    summary.addRaw("field_rms_error", "null");
    summary.addRaw("field_rms_debiased", "null");
  }
  char noiseText[64] = "", errorText[96] = "", rangeText[48] = "";
  if (rangeError.groups == kJackknifeGroups) std::snprintf(rangeText, sizeof rangeText, " +- %.2g", rangeError.error);
  if (noise >= 0) std::snprintf(noiseText, sizeof noiseText, " (sampling noise %.2g m/s per window)", noise);
  if (jack.groups == kJackknifeGroups)
    std::snprintf(errorText, sizeof errorText, ", +- %.2g m/s (debiased %.4g m/s)", jack.error, jack.debiased);
  std::fprintf(stderr, "vibrobed: velocity field over %d samples, %d windows: v_z 10-90 %% range %.4g%s m/s, RMS %.4g m/s%s%s\n",
               velocity_.fields(), windows, hz.p90 - hz.p10, rangeText, sim::spatialRms(v.vx, v.vz, &mask), errorText,
               noiseText);
}

ImpactAnalysis::ImpactAnalysis(const sim::Model& model) {
  if (!model.intruder.enabled) return;
  enabled_ = true;
  double rSmall = 0;
  for (int s = 0; s < model.nSpecies; ++s)
    if (!model.isIntruder(s)) rSmall = std::max(rSmall, model.species[s].radius);
  bin_ = model.analysis.voidBin > 0 ? model.analysis.voidBin : 4 * rSmall;
  csv_ = "t,x,z,vx,vz,depth,void_depth,open,closed,lid_z\n";
}

void ImpactAnalysis::afterStep(const sim::Model& model, const sim::State& state) {
  if (!enabled_ || !state.intruderReleased || state.time < next_ - 0.5 * model.particleTimeStep) return;
  next_ = state.time + model.outputInterval;
  const int I = sim::findIntruder(model, state);
  if (I < 0) return;
  const double R = state.radius[I];
  if (tracker_.empty()) {
    // the bed at the release: bulk solids fraction (upper quartile of the filled bins across the
    // whole width) and its surface (top of the highest bin holding half of it)
    const std::vector<double> f = sim::columnSolidsFraction(model, state, 0.5 * model.box.size.x, model.box.size.x, bin_);
    std::vector<double> filled;
    for (double x : f)
      if (x > 0.05) filled.push_back(x);
    std::sort(filled.begin(), filled.end());
    const double bulk = filled.empty() ? 0.0 : filled[filled.size() * 3 / 4];
    threshold_ = 0.5 * bulk;
    surface_ = 0;
    for (size_t k = 0; k < f.size(); ++k)
      if (f[k] >= threshold_ && threshold_ > 0) surface_ = (k + 1) * bin_;
    tracker_.emplace_back(surface_, bin_);
    speed_ = sim::norm(state.velocity[I]);
    // a bed still collapsing from its deposition (packing.settle_time too short) meets the sphere
    // moving: its RMS velocity against 0.1 sqrt(g d), the speed of a fall through a tenth of d
    double sum = 0, dMean = 0;
    int n = 0;
    for (int i = 0; i < state.nParticles; ++i)
      if (i != I && state.invMass[i] > 0) {
        sum += sim::norm2(state.velocity[i]);
        dMean += 2 * state.radius[i];
        ++n;
      }
    if (n > 0) {
      bedRms_ = std::sqrt(sum / n);
      bedRmsLimit_ = 0.1 * std::sqrt(sim::norm(model.gravity) * dMean / n);
      if (bedRms_ > bedRmsLimit_) {
        char line[320];
        std::snprintf(line, sizeof line,
                      "vibrobed: notice: the bed still moves at the release (t = %.4g s): RMS bead velocity %.3g m/s "
                      "> 0.1 sqrt(g d) = %.3g m/s; a longer packing.settle_time lets it come to rest first",
                      state.time, bedRms_, bedRmsLimit_);
        printRunNotice(line);
      }
    }
  }
  const sim::Vec3 p = state.position[I], v = state.velocity[I];
  const std::vector<double> column = sim::columnSolidsFraction(model, state, p.x, R, bin_);
  const sim::VoidState s = sim::measureVoid(column, bin_, p.z + R, surface_, threshold_);
  tracker_.front().add(state.time, p.z, R, s);
  csv_ += row("%.9g", {state.time, p.x, p.z, v.x, v.z, surface_ - p.z, s.depth, double(s.open), double(s.closed),
                       s.closed ? s.lidZ : 0.0});
  ++rows_;
}

void ImpactAnalysis::write(const sim::Model& model, const std::string& dir, JsonObject& summary) const {
  if (!enabled_) return;
  writeFileAtomically(dir + "/trajectory.csv", csv_);
  summary.add("intruder_radius", model.species[model.intruder.species].radius);
  summary.add("impact_speed", speed_);
  summary.add("gravity", -model.gravity.z);
  summary.add("trajectory_rows", rows_);
  summary.add("void_bin", bin_);
  summary.add("bed_surface", surface_);
  summary.add("void_threshold", threshold_);
  if (!tracker_.empty()) {
    summary.add("bed_rms_velocity_at_release", bedRms_);
    summary.add("bed_at_rest_at_release", bedRms_ <= bedRmsLimit_);
  }
  const sim::VoidCollapseTracker* t = tracker();
  summary.add("collapse_detected", t && t->collapsed());
  if (!t) return;
  summary.add("impact_time", t->impactTime());
  summary.add("void_depth_max", t->maxVoidDepth());
  if (t->collapsed()) {
    summary.add("z_c", t->collapseDepth());
    summary.add("t_c", t->collapseTime());
    summary.add("t_c_close", t->closeTime());
    std::fprintf(stderr, "vibrobed: impact at %.3g m/s: void %.4g m deep, collapse at z_c = %.4g m below the surface, %.4g s after the impact\n",
                 speed_, t->maxVoidDepth(), t->collapseDepth(), t->collapseTime());
  } else {
    std::fprintf(stderr, "vibrobed: impact at %.3g m/s: void %.4g m deep, no collapse detected\n", speed_, t->maxVoidDepth());
  }
}

void FieldAnalysis::save(sim::ArchiveWriter& out) const {
  out.tag("FANL");
  out.pod(next_);
  out.pod(havePrevious_);
  sim::saveSnapshot(out, previous_);
  velocity_.save(out);
  flux_.save(out);
  out.pod(blockSize_);
  out.pod(uint64_t(blocks_.size()));
  for (const sim::FieldAverage& b : blocks_) b.save(out);
}

void FieldAnalysis::load(sim::ArchiveReader& in) {
  in.tag("FANL");
  in.pod(next_);
  in.pod(havePrevious_);
  sim::loadSnapshot(in, previous_);
  velocity_.load(in);
  flux_.load(in);
  in.pod(blockSize_);
  uint64_t n = 0;
  in.pod(n);
  if (n > kMaxBlocks) throw std::runtime_error("checkpoint: " + std::to_string(n) + " field blocks (at most 32)");
  blocks_.assign(n, sim::FieldAverage{});
  for (sim::FieldAverage& b : blocks_) b.load(in);
}

void ImpactAnalysis::save(sim::ArchiveWriter& out) const {
  out.tag("IANL");
  for (double v : {next_, bin_, surface_, threshold_, speed_, bedRms_, bedRmsLimit_}) out.pod(v);
  out.str(csv_);
  out.pod(rows_);
  const bool released = !tracker_.empty();
  out.pod(released);
  if (released) tracker_.front().save(out);
}

void ImpactAnalysis::load(sim::ArchiveReader& in) {
  in.tag("IANL");
  for (double* v : {&next_, &bin_, &surface_, &threshold_, &speed_, &bedRms_, &bedRmsLimit_}) in.pod(*v);
  in.str(csv_);
  in.pod(rows_);
  bool released = false;
  in.pod(released);
  tracker_.clear();
  if (released) {
    tracker_.emplace_back(surface_, bin_);
    tracker_.front().load(in);
  }
}

}  // namespace vibrobed::app
