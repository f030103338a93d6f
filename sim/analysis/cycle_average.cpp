// Phase-binned averages over vibration cycles (thesis §4.4, fig. 4.4): the gap between bed and
// plate and the packing fraction of the bed region.
//
// Packing fraction phi: solids volume of the mobile particles over the box floor area times the
// bed thickness, from the gap (1 % quantile of particle bottoms, so a few stragglers below a
// lifted bed do not close the gap) to the surface (mean centre height of the top 5 %).
#include "sim/analysis/cycle_average.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace vibrobed::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

BedExtent measureBedExtent(const Model& model, const State& state) {
  BedExtent e;
  std::vector<double> bottoms, centres;
  bottoms.reserve(state.nParticles);
  centres.reserve(state.nParticles);
  for (int i = 0; i < state.nParticles; ++i) {
    if (state.invMass[i] == 0 || !std::isfinite(state.position[i].z)) continue;
    const double r = state.radius[i];
    bottoms.push_back(state.position[i].z - r);
    centres.push_back(state.position[i].z);
    e.solidsVolume += 4.0 / 3.0 * kPi * r * r * r;
  }
  if (centres.empty()) return e;
  const size_t q = bottoms.size() / 100;
  std::nth_element(bottoms.begin(), bottoms.begin() + q, bottoms.end());
  e.bottom = std::max(0.0, bottoms[q]);
  const size_t top = std::max<size_t>(1, centres.size() / 20);
  std::nth_element(centres.begin(), centres.end() - top, centres.end());
  double sum = 0;
  for (size_t k = centres.size() - top; k < centres.size(); ++k) sum += centres[k];
  e.top = sum / top;
  const double thickness = e.top - e.bottom;
  const double area = model.box.size.x * model.box.size.y;
  e.packingFraction = thickness > 0 && area > 0 ? e.solidsVolume / (area * thickness) : 0;
  return e;
}

double vibrationPhase(const Vibration& v, double t) {
  const double since = t - v.startTime;
  if (since <= 0 || v.frequency <= 0) return 0;
  const double cycles = since * v.frequency;
  return cycles - std::floor(cycles);
}

CycleAccumulator::CycleAccumulator(int nPhaseBins)
    : count_(nPhaseBins, 0), gap_(nPhaseBins, 0), phi_(nPhaseBins, 0), hRel_(nPhaseBins, 0) {
  assert(nPhaseBins > 0 && "a cycle needs at least one phase bin");
}

void CycleAccumulator::add(double phase, double gap, double packingFraction, double hRel) {
  const int bin = std::clamp(int(phase * nBins()), 0, nBins() - 1);
  ++count_[bin];
  gap_[bin] += gap;
  phi_[bin] += packingFraction;
  hRel_[bin] += hRel;
}

double CycleAccumulator::meanGap(int b) const { return count_[b] ? gap_[b] / count_[b] : 0; }
double CycleAccumulator::meanPackingFraction(int b) const { return count_[b] ? phi_[b] / count_[b] : 0; }
double CycleAccumulator::meanHRel(int b) const { return count_[b] ? hRel_[b] / count_[b] : 0; }

void CycleAccumulator::save(ArchiveWriter& out) const {
  out.vec(count_);
  out.vec(gap_);
  out.vec(phi_);
  out.vec(hRel_);
}

void CycleAccumulator::load(ArchiveReader& in) {
  const size_t bins = count_.size();
  in.vec(count_);
  in.vec(gap_);
  in.vec(phi_);
  in.vec(hRel_);
  if (count_.size() != bins || gap_.size() != bins || phi_.size() != bins || hRel_.size() != bins)
    throw CheckpointError("checkpoint: the cycle average has another number of phase bins");
}

}  // namespace vibrobed::sim
