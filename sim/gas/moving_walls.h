// Lab-frame moving walls in the fixed gas grid (thesis §2.3.2, §2.3.4): where the bottom and top
// plates are, the wall volume of each cell layer (eqs. 2.30-2.33) and which layers take part.
#pragma once
#include <vector>

#include "sim/model.h"
#include "sim/state.h"

namespace vibrobed::sim {

// a layer whose open fraction is at most this is a wall cell (removed from the update, §2.3.4).
// Not 0: a sliver of 1e-9 left by a plate that moved 0.4 cells in the step has a mass defect that
// round-off keeps above eq. 2.38 (measured in the stress case); the 1e-6 of a cell volume it
// neglects is handed on with the sliver's mass, which stays conserved
constexpr double kMinOpenFraction = 1e-6;
// eq. 2.38: the tolerance is relaxed in cells with a porosity below this
constexpr double kNearlyEmptyVoidFraction = 1e-3;

// gas region between the plates, in grid coordinates (height above GasModel::gridBottom) [m]
struct PlatePositions {
  double bottom = 0, top = 0;    // zeta_b, zeta_t [m]; an open (pressure) face sits at the grid edge
  double vBottom = 0, vTop = 0;  // plate velocities [m/s], eq. 2.23
};
PlatePositions platePositionsAt(const Model& model, double t);

// eps_wall (eq. 2.32) of layer k: the part of the layer between the plates [-]
double layerOpenFraction(const GasModel& gas, const PlatePositions& p, int k);
inline bool layerActive(double open) { return open > kMinOpenFraction; }
// the part of the z-staggered cell around face k (k = 1 .. nz-1) between the plates [-]
// (eps_stagg,wall of eq. 2.45)
double staggeredOpenFraction(const GasModel& gas, const PlatePositions& p, int k);
// the shares (lo, hi) of a layer's gas region below and above the layer's centre [-], sum 1;
// (1/2, 1/2) in an uncut layer. The drag of a cut cell's emulsion spreads over its gas region
// only, which gives eqs. 2.44-2.46.
void layerShares(const GasModel& gas, const PlatePositions& p, int k, double& lo, double& hi);

// eps_wall of every layer at time t into out (nz values; all 1 in the box frame)
void wallFractionsAt(const Model& model, double t, std::vector<double>& out);

// Brings GasState::voidFraction to the wall position at state.time: eps = eps_wall eps_em with
// the emulsion void fraction eps_em = eps / eps_wall (eq. 2.33) kept from the last mapping.
void updateWallFractions(const Model& model, State& state);

}  // namespace vibrobed::sim

namespace vibrobed::sim {

// what a z face is in this gas step of the lab frame
enum class ZFaceRole : char { Closed, Solved, Inflow };

// the lab-frame geometry of one gas step [t - DT, t]
struct LabStep {
  PlatePositions now, before;          // plates at t and t - DT
  std::vector<double> open, openOld;   // eps_wall per layer at t and t - DT [-] (nz)
  std::vector<char> active, activeOld; // the layer takes part in the update (nz)
  std::vector<ZFaceRole> zRole;        // (nz + 1)
  std::vector<double> zFraction;       // part of DT a z face carries flux, fig. 2.6 (nz + 1)
  std::vector<double> stagOpen;        // eps_stagg,wall of each z face (eq. 2.45); 1 at the grid edges (nz + 1)
  int first = 0, last = -1;            // lowest and highest active layer
  int removed = 0, added = 0;          // layer changes in this step
};

// Before the momentum step (thesis §2.3.4, fig. 2.13 'Wall In Cell' and 'Update Walls'): eps to the
// wall position at state.time; massOld = (eps rho)^n per cell; a layer the wall has emptied hands
// its mass and x/y momentum to the nearest layer in the direction of vibration; a layer it uncovers
// starts with the pressure of eq. 2.34 and the velocities of its neighbour, and the flux into it is
// fractioned (fig. 2.6); the roles of the z faces; the ghost velocities of eqs. 2.35-2.37.
void beginLabStep(const Model& model, State& state, double DT, std::vector<double>& massOld, LabStep& ls);

// normal velocity on the z faces in and next to the walls: the linear extrapolation of eq. 2.37
// from the gas field on the face under (over) the plate's cell, the plate velocity further in
void setWallGhostVelocities(const Model& model, GasState& s, const LabStep& ls);

}  // namespace vibrobed::sim
