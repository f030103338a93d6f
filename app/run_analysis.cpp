// Segregation output of `vibrobed run` (thesis §4.3-4.5): the concentration profile and its
// classification at the end of the run, and gap / packing fraction / h_rel over a cycle (fig. 4.4).
#include "app/run_analysis.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "sim/analysis/bed_stats.h"
#include "sim/analysis/segregation.h"

namespace vibrobed::app {

namespace {

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace

RunAnalysis::RunAnalysis(const sim::Model& model, int profileBins, int phaseBins)
    : profileBins_(profileBins), cycle_(phaseBins) {
  const sim::Vibration& v = model.vibration;
  if (v.frequency > 0 && v.amplitude > 0) {
    sampleInterval_ = 1.0 / (v.frequency * 4 * phaseBins);
    nextSample_ = std::max(0.0, v.startTime) + 1.0 / v.frequency;
  }
}

void RunAnalysis::afterStep(const sim::Model& model, const sim::State& state) {
  if (sampleInterval_ == 0 || state.time < nextSample_) return;
  nextSample_ += sampleInterval_ * std::max(1.0, std::floor((state.time - nextSample_) / sampleInterval_) + 1);
  const sim::BedExtent e = sim::measureBedExtent(model, state);
  const double hRel = sim::computeBedStats(model, state, false).hRel;
  if (!std::isfinite(e.packingFraction) || !std::isfinite(hRel)) return;
  cycle_.add(sim::vibrationPhase(model.vibration, state.time), e.bottom, e.packingFraction, hRel);
}

void RunAnalysis::write(const sim::Model& model, const sim::State& state, const std::string& dir,
                        JsonObject& summary) const {
  const sim::ConcentrationProfile p = sim::computeConcentrationProfile(model, state, profileBins_);
  std::string csv = "z_low,z_high,solids_fraction";
  for (const std::string& name : p.speciesNames) csv += ",volume_" + name;
  for (const std::string& name : p.speciesNames) csv += ",fraction_" + name;
  csv += "\n";
  const double binVolume = model.box.size.x * model.box.size.y * p.binHeight;
  for (int b = 0; b < p.nBins(); ++b) {
    csv += format("%.9g", p.bottom + b * p.binHeight) + format(",%.9g", p.bottom + (b + 1) * p.binHeight);
    csv += format(",%.6g", binVolume > 0 ? p.solidsVolume(b) / binVolume : 0.0);
    for (int s = 0; s < p.nSpecies; ++s) csv += format(",%.9g", p.binVolume(b, s));
    for (int s = 0; s < p.nSpecies; ++s) csv += format(",%.6g", p.fraction(b, s));
    csv += "\n";
  }
  writeFileAtomically(dir + "/profile.csv", csv);

  csv = "phase,plate_z,gap,packing_fraction,h_rel,samples\n";
  for (int b = 0; b < cycle_.nBins(); ++b) {
    const double phase = cycle_.binCentre(b);
    csv += format("%.6g", phase) + format(",%.9g", model.vibration.amplitude * std::sin(2 * M_PI * phase));
    csv += format(",%.9g", cycle_.meanGap(b)) + format(",%.6g", cycle_.meanPackingFraction(b));
    csv += format(",%.9g", cycle_.meanHRel(b)) + "," + std::to_string(cycle_.samples(b)) + "\n";
  }
  writeFileAtomically(dir + "/cycle.csv", csv);

  const sim::SegregationMeasures m = sim::measureSegregation(p);
  summary.add("classification", sim::classifySegregation(m));
  summary.add("segregation_intensity", m.intensity);
  summary.add("light_share_above", m.otherAbove);
  summary.add("light_share_below", m.otherBelow);
  summary.add("frequency", model.vibration.frequency);
  summary.add("amplitude", model.vibration.amplitude);
  const double g = -model.gravity.z;
  summary.add("gamma", g > 0 ? model.vibration.gamma(g) : 0.0);
}

void RunAnalysis::save(sim::ArchiveWriter& out) const {
  out.tag("RANL");
  out.pod(nextSample_);
  cycle_.save(out);
}

void RunAnalysis::load(sim::ArchiveReader& in) {
  in.tag("RANL");
  in.pod(nextSample_);
  cycle_.load(in);
}

}  // namespace vibrobed::app
