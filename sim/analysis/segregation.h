// Layer analysis of a binary bed (thesis §4.3-4.5): concentration of each species vs height and
// the classification of the final state as bronze on top, sandwich, bronze at the bottom or mixed.
#pragma once
#include <string>
#include <vector>

#include "sim/model.h"
#include "sim/state.h"

namespace vibrobed::sim {

// Solids volume per species in horizontal bins of equal height over the bed (mobile particles,
// box frame). A particle counts fully in the bin holding its centre.
struct ConcentrationProfile {
  double bottom = 0;                       // lower edge of bin 0 [m], box frame
  double binHeight = 0;                    // [m]
  int nSpecies = 0;
  int densest = 0;                         // species whose layer is classified (bronze)
  std::vector<std::string> speciesNames;   // (nSpecies)
  std::vector<double> volume;              // [m^3] (nBins x nSpecies) row-major
  int particles = 0;                       // particles counted; 0 = unknown (synthetic profile)

  int nBins() const { return nSpecies ? int(volume.size()) / nSpecies : 0; }
  double binVolume(int bin, int species) const { return volume[size_t(bin) * nSpecies + species]; }
  double solidsVolume(int bin) const;      // all species [m^3]
  // volume fraction of a species among the solids of a bin [-]; 0 for an empty bin
  double fraction(int bin, int species) const;
};

// Bins span the mobile particles from the lowest bottom (z - r) to the highest top (z + r).
ConcentrationProfile computeConcentrationProfile(const Model& model, const State& state, int nBins = 20);

// A profile from given per-bin volumes (tests, synthetic profiles).
ConcentrationProfile makeProfile(const std::vector<std::vector<double>>& volumePerBinAndSpecies, int densest,
                                 double bottom = 0, double binHeight = 1);

struct SegregationMeasures {
  std::vector<double> sliceFraction;  // densest fraction in equal-solids-volume slices, bottom up
  double meanFraction = 0;            // c0: densest-species fraction of the whole bed [-]
  double intensity = 0;               // Danckwerts intensity of segregation I in [0, 1] [-]
  double otherAbove = 0;  // share of the other species' volume above 90 % of the densest one [-]
  double otherBelow = 0;  // share of the other species' volume below 10 % of the densest one [-]
};

// Classifier thresholds; the defaults are documented in segregation.cpp and docs/validation.md.
struct ClassifierThresholds {
  int slices = 10;             // equal-solids-volume slices the bed is cut into (at most)
  int particlesPerSlice = 100;  // fewer slices for small beds, so each holds this many
  double mixedIntensity = 0.3;  // I below this: "mixed"
  double layerQuantile = 0.1;  // the densest-rich layer runs from this quantile to 1 - it
  double otherShare = 0.15;    // a glass-rich layer must hold at least this share of the glass
};

SegregationMeasures measureSegregation(const ConcentrationProfile& profile, const ClassifierThresholds& t = {});

// "top" (bronze on top) | "middle" (sandwich) | "bottom" | "mixed"
std::string classifySegregation(const ConcentrationProfile& profile, const ClassifierThresholds& t = {});
std::string classifySegregation(const SegregationMeasures& measures, const ClassifierThresholds& t = {});

}  // namespace vibrobed::sim
