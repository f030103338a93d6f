// GasView: cell-centred lab-frame gas velocity (box velocity added in the box frame) for the arrow
// and field passes; in the lab frame the fixed grid's origin and the wall fractions for the overlay.
#include "render/gas_view.h"

#include "sim/gas/flow_solver.h"
#include "sim/gas/moving_walls.h"
#include "sim/particle_frame.h"

namespace vibrobed::render {

const GasGrid* GasView::update(const sim::Model& model, const sim::State& state) {
  if (!model.gas.enabled || state.gas.pressure.empty()) return nullptr;
  const sim::GasModel& g = model.gas;
  velocity_.resize(g.nCells());
  for (int c = 0; c < g.nCells(); ++c) velocity_[c] = sim::labGasVelocity(model, state, c);
  grid_.nx = g.cells[0];
  grid_.ny = g.cells[1];
  grid_.nz = g.cells[2];
  grid_.cellSize = {g.cellSize[0], g.cellSize[1], g.cellSize[2]};
  grid_.origin = {0, 0, 0};
  grid_.wallFraction = nullptr;
  if (g.labFrame()) {
    // the grid is fixed in the lab: its origin in the box frame of this time
    const double boxZ = sim::particleFrameAt(model, state.time).z;  // the particle frame (the bottom plate)
    grid_.origin.z = g.gridBottom - boxZ;
    grid_.wallFraction = &state.gas.wallFraction;
    const sim::PlatePositions p = sim::platePositionsAt(model, state.time);
    grid_.plateBottom = grid_.origin.z + p.bottom;
    grid_.plateTop = grid_.origin.z + p.top;
  }
  grid_.voidFraction = &state.gas.voidFraction;
  grid_.pressure = &state.gas.pressure;
  grid_.velocity = &velocity_;
  return &grid_;
}

}  // namespace vibrobed::render
