// Concentration profiles and the segregation classifier (thesis §4.3-4.5, figs. 4.1, 4.2, 4.6).
//
// The classifier works in a volume coordinate, not in height: the bed is cut into
// `slices` (10) layers of equal solids volume, bottom up, so the loose surface of a bed in
// flight weighs no more than it holds; small beds get fewer slices (at least 3), so that each
// holds about 100 particles where it can. With c_s the densest-species (bronze) volume fraction of
// slice s and c0 that of the whole bed:
//   1. intensity of segregation (Danckwerts) I = rms_s(c_s - c0) / sqrt(c0 (1 - c0)); 0 for a
//      perfect mix, 1 for complete separation. I < 0.3 is "mixed". A random mix of n particles
//      per slice gives I ~ 1/sqrt(n) (0.1 for 100); complete bronze on top of the 1:3 thesis
//      mixture gives I = 0.93 with 10 slices, 0.82 with 3.
//   2. the bronze-rich layer runs from the level below which 10 % of the bronze lies to the
//      level below which 90 % lies (within a height bin the solids are taken as evenly spread).
//   3. a glass-rich layer exists above (below) it when at least 15 % of the glass volume lies
//      above (below) it. For the 1:3 mixture that is a glass layer of at least 11 % of the bed,
//      about 0.7 mm of the thesis's 6.5 mm bed; glass spilled over the bronze by surface
//      tilting (fig. 4.2) stays below that.
//      glass above and below: "middle" (sandwich); only below: "top"; only above: "bottom";
//      neither (the rich layer spans the bed): "mixed".
#include "sim/analysis/segregation.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "sim/analysis/bed_stats.h"

namespace vibrobed::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

double ConcentrationProfile::solidsVolume(int bin) const {
  double v = 0;
  for (int s = 0; s < nSpecies; ++s) v += binVolume(bin, s);
  return v;
}

double ConcentrationProfile::fraction(int bin, int species) const {
  const double total = solidsVolume(bin);
  return total > 0 ? binVolume(bin, species) / total : 0.0;
}

ConcentrationProfile computeConcentrationProfile(const Model& model, const State& state, int nBins) {
  assert(nBins > 0 && "a profile needs at least one bin");
  ConcentrationProfile p;
  p.nSpecies = model.nSpecies;
  p.densest = densestSpecies(model);
  for (const Species& s : model.species) p.speciesNames.push_back(s.name);
  p.volume.assign(size_t(nBins) * p.nSpecies, 0.0);
  double lo = 1e300, hi = -1e300;
  for (int i = 0; i < state.nParticles; ++i) {
    if (state.invMass[i] == 0 || !std::isfinite(state.position[i].z)) continue;
    lo = std::min(lo, state.position[i].z - state.radius[i]);
    hi = std::max(hi, state.position[i].z + state.radius[i]);
  }
  if (hi <= lo) return p;
  p.bottom = lo;
  p.binHeight = (hi - lo) / nBins;
  for (int i = 0; i < state.nParticles; ++i) {
    if (state.invMass[i] == 0 || !std::isfinite(state.position[i].z)) continue;
    const int bin = std::clamp(int((state.position[i].z - lo) / p.binHeight), 0, nBins - 1);
    const double r = state.radius[i];
    p.volume[size_t(bin) * p.nSpecies + state.species[i]] += 4.0 / 3.0 * kPi * r * r * r;
    ++p.particles;
  }
  return p;
}

ConcentrationProfile makeProfile(const std::vector<std::vector<double>>& v, int densest, double bottom,
                                 double binHeight) {
  ConcentrationProfile p;
  p.nSpecies = v.empty() ? 0 : int(v[0].size());
  p.densest = densest;
  p.bottom = bottom;
  p.binHeight = binHeight;
  for (int s = 0; s < p.nSpecies; ++s) p.speciesNames.push_back("species" + std::to_string(s));
  for (const auto& row : v) {
    assert(int(row.size()) == p.nSpecies && "every bin needs a volume per species");
    p.volume.insert(p.volume.end(), row.begin(), row.end());
  }
  return p;
}

SegregationMeasures measureSegregation(const ConcentrationProfile& p, const ClassifierThresholds& t) {
  SegregationMeasures m;
  int nSlices = std::max(1, t.slices);
  if (p.particles > 0) nSlices = std::clamp(p.particles / std::max(1, t.particlesPerSlice), std::min(3, nSlices), nSlices);
  double total = 0, dense = 0;
  for (int b = 0; b < p.nBins(); ++b) total += p.solidsVolume(b), dense += p.binVolume(b, p.densest);
  m.sliceFraction.assign(nSlices, 0.0);
  if (total <= 0) return m;
  m.meanFraction = dense / total;

  // re-bin into equal-volume slices; a bin's solids are spread evenly over its cumulative range
  std::vector<double> sliceDense(nSlices, 0.0);
  const double sliceVolume = total / nSlices;
  double below = 0;
  for (int b = 0; b < p.nBins(); ++b) {
    const double v = p.solidsVolume(b);
    if (v <= 0) continue;
    const double c = p.binVolume(b, p.densest) / v;
    const int first = std::min(nSlices - 1, int(below / sliceVolume));
    for (int s = first; s < nSlices && s * sliceVolume < below + v; ++s) {
      const double overlap = std::min(below + v, (s + 1) * sliceVolume) - std::max(below, s * sliceVolume);
      if (overlap > 0) sliceDense[s] += c * overlap;
    }
    below += v;
  }
  double sumSq = 0;
  for (int s = 0; s < nSlices; ++s) {
    m.sliceFraction[s] = sliceDense[s] / sliceVolume;
    sumSq += (m.sliceFraction[s] - m.meanFraction) * (m.sliceFraction[s] - m.meanFraction);
  }
  const double c0 = m.meanFraction, var0 = c0 * (1 - c0);
  m.intensity = var0 > 0 ? std::min(1.0, std::sqrt(sumSq / nSlices / var0)) : 0.0;

  // the other species' volume below the 10 % and 90 % levels of the densest one
  const int other = p.nSpecies == 2 ? 1 - p.densest : -1;
  auto otherVolume = [&](int b) { return other >= 0 ? p.binVolume(b, other) : p.solidsVolume(b) - p.binVolume(b, p.densest); };
  auto otherBelowLevel = [&](double q) {
    double d = 0, o = 0;
    for (int b = 0; b < p.nBins(); ++b) {
      const double db = p.binVolume(b, p.densest), ob = otherVolume(b);
      if (db > 0 && d + db >= q * dense) return o + ob * (q * dense - d) / db;
      d += db, o += ob;
    }
    return o;
  };
  const double otherTotal = total - dense;
  if (otherTotal > 0 && dense > 0) {
    m.otherBelow = otherBelowLevel(t.layerQuantile) / otherTotal;
    m.otherAbove = 1 - otherBelowLevel(1 - t.layerQuantile) / otherTotal;
  }
  return m;
}

std::string classifySegregation(const SegregationMeasures& m, const ClassifierThresholds& t) {
  if (m.intensity < t.mixedIntensity) return "mixed";
  const bool glassAbove = m.otherAbove >= t.otherShare, glassBelow = m.otherBelow >= t.otherShare;
  if (glassAbove && glassBelow) return "middle";
  if (glassBelow) return "top";
  if (glassAbove) return "bottom";
  return "mixed";
}

std::string classifySegregation(const ConcentrationProfile& profile, const ClassifierThresholds& t) {
  return classifySegregation(measureSegregation(profile, t), t);
}

}  // namespace vibrobed::sim
