// Particle -> grid volume weighting (thesis eq. 2.14, "Lagrange to staggered" of fig. 2.13):
// a sphere straddling a cell face contributes its exact slab volume to each cell.
#pragma once
#include "sim/model.h"
#include "sim/state.h"
#include "sim/workspace.h"

namespace vibrobed::sim {

constexpr int kMaxCellSpan = 8;  // cells a particle may cover along one axis (R <= 3.5 cells)

// Fractions of a sphere's volume per cell along one axis; they sum to 1 (the outermost cells
// take any part beyond the box walls).
struct AxisWeights {
  int first = 0;  // first cell index along the axis
  int count = 0;
  double w[kMaxCellSpan] = {};
};
AxisWeights axisWeights(double x, double radius, double h, int n);

// w_ic of every particle (CSR) for the given positions
void computeParticleWeights(const Model& model, const std::vector<Vec3>& position, const std::vector<double>& radius,
                            const std::vector<std::int32_t>& species, int n, GasParticleWeights& out);

// eps_c = 1 - sum_i w_ic V_i / V_cell over all particles (eq. 2.14), w_ic = product of the three
// axis fractions (exact for a sphere cut by one face). Then maps the drag coefficients to the
// faces (mapDragToGrid), so both use the same positions.
void computeVoidFraction(const Model& model, State& state, Workspace& work);

}  // namespace vibrobed::sim
