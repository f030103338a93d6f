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
  // Granular temperature per species, theta_s = <|v - u|^2> / 3 [m^2/s^2] (kinetic theory's
  // m^2/s^2 convention, T_s = m theta_s), with u the mass-averaged velocity of the bed particles in
  // the same x-z cell (temperatureCellDiameters mean diameters wide, the box depth deep). Particles
  // alone in their cell are left out. 0 for the intruder and for a species with no particle counted.
  // In a dilute bed under gravity n_s ~ exp(-g z / theta_s), so unequal theta_s sort the species
  // by height even at equal size.
  std::vector<double> granularTemperature;
  // theta of the densest over the lightest species where both share a cell: sum_c N_c theta_d,c /
  // sum_c N_c theta_l,c over the cells holding both (N_c the cell's counted particles), so that a
  // species' place in the bed (a hot dilute top, a cold packed core) does not enter it.
  // 1: equal agitation per unit mass; m_l / m_d: energy equipartition. 0 if no cell holds both.
  double temperatureRatioLocal = 0;
};

constexpr double temperatureCellDiameters = 4.0;

// temperatures = false leaves granularTemperature and temperatureRatioLocal out (two more passes
// over the particles), for callers that only need heights.
BedStats computeBedStats(const Model& model, const State& state, bool temperatures = true);

// indices of the densest and lightest species (h_rel = h[densest] - h[lightest])
int densestSpecies(const Model& model);
int lightestSpecies(const Model& model);
// the bed has two densities, so h_rel and BedStats::temperatureRatioLocal compare two species
inline bool hasTwoDensities(const Model& model) { return densestSpecies(model) != lightestSpecies(model); }

}  // namespace vibrobed::sim
