// Bed–plate gap, packing fraction and h_rel over one vibration cycle, phase-binned and averaged
// over cycles (thesis §4.4, fig. 4.4).
#pragma once
#include <vector>

#include "sim/archive.h"
#include "sim/model.h"
#include "sim/state.h"

namespace vibrobed::sim {

// Where the bed is, for the packing fraction and the gap (mobile particles, box frame).
struct BedExtent {
  double bottom = 0;         // gap: 1 % quantile of the particle bottoms z - r above the plate [m]
  double top = 0;            // surface: mean centre height of the top 5 % of particles [m]
  double solidsVolume = 0;   // sum of 4/3 pi r^3 [m^3]
  double packingFraction = 0;  // phi = solidsVolume / (L_x L_y (top - bottom)) [-]
};

BedExtent measureBedExtent(const Model& model, const State& state);

// Vibration phase in [0, 1): 0 when the plate passes its equilibrium position moving up
// (z = A, eq. 2.22 with sin = 0), as fig. 4.4 starts; 0 before the vibration starts.
double vibrationPhase(const Vibration& vibration, double t);

// Sums per phase bin; feed it samples (phase, gap, phi, h_rel) after steps.
class CycleAccumulator {
 public:
  explicit CycleAccumulator(int nPhaseBins = 20);
  void add(double phase, double gap, double packingFraction, double hRel);
  int nBins() const { return int(count_.size()); }
  long long samples(int bin) const { return count_[bin]; }
  double binCentre(int bin) const { return (bin + 0.5) / nBins(); }
  double meanGap(int bin) const;              // [m]
  double meanPackingFraction(int bin) const;  // [-]
  double meanHRel(int bin) const;             // [m]
  void save(ArchiveWriter& out) const;        // checkpoint (sim/checkpoint.h)
  void load(ArchiveReader& in);

 private:
  std::vector<long long> count_;
  std::vector<double> gap_, phi_, hRel_;
};

}  // namespace vibrobed::sim
