// Bed statistics for stats.csv: energies, heights per species, h_rel (thesis ch. 4, fig. 4.3).
#pragma once
#include <vector>

#include "sim/model.h"
#include "sim/state.h"

namespace vibrobed::sim {

struct BedStats {
  double time = 0;             // [s]
  double boxZ = 0;             // lab position of the plate [m], eq. 2.22
  double kineticEnergy = 0;    // translational, lab frame [J]
  double rotationalEnergy = 0; // [J]
  std::vector<double> meanHeight;  // per species, above the plate [m] (mobile particles)
  double hRel = 0;             // <h> densest species - <h> lightest species [m] (bronze - glass)
  double bedHeight = 0;        // mean height of the top 5 % of mobile particles [m]
  double bedBottom = 0;        // lowest particle bottom above the plate: the gap [m]
};

BedStats computeBedStats(const Model& model, const State& state);

// indices of the densest and lightest species (h_rel = h[densest] - h[lightest])
int densestSpecies(const Model& model);
int lightestSpecies(const Model& model);

}  // namespace vibrobed::sim
