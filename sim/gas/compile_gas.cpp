// compileGas: the gas.* scene keys -> GasModel (thesis §2.2.8; boundary flags of §2.3.4).
#include "sim/gas/compile_gas.h"

#include <cmath>
#include <string>

namespace vibrobed::sim {

namespace {

const char* kFaceNames[6] = {"left", "right", "front", "back", "bottom", "top"};

GasBoundary boundaryFromName(const std::string& name) {
  if (name == "no-slip") return GasBoundary::NoSlipWall;
  if (name == "inflow") return GasBoundary::Inflow;
  if (name == "pressure") return GasBoundary::Pressure;
  return GasBoundary::FreeSlipWall;
}

// the lab-frame set-ups the solver handles (§2.3.4): horizontal plates that move less than a cell
// per gas step and stay two cells apart; open (pressure) ends fixed at the grid edge; no side inflow
void checkLabFrame(SceneReader& reader, const Model& model) {
  const GasModel& gas = model.gas;
  const double A = model.vibration.amplitude, h = gas.cellSize[2];
  const double stroke = A * model.vibration.omega() * gas.timeStep;
  if ((gas.bottomMoves || gas.topMoves) && stroke >= 0.5 * h)
    throw reader.error("gas.time_step", "< " + formatNumber(0.5 * h / (A * model.vibration.omega())) + " s",
                       "a lab-frame plate may move at most half a cell height per gas step");
  const bool bottomOpen = gas.boundary[kBottom].type == GasBoundary::Pressure;
  const bool topOpen = gas.boundary[kTop].type == GasBoundary::Pressure;
  if (bottomOpen && gas.bottomMoves && A > 0)
    throw reader.error("gas.moving_walls", "\"top\" or \"none\" with boundary.bottom = \"pressure\"",
                       "an open (pressure) end is fixed at the grid edge in the lab frame");
  if (topOpen && gas.topMoves && A > 0)
    throw reader.error("gas.moving_walls", "\"bottom\" or \"none\" with boundary.top = \"pressure\"",
                       "an open (pressure) end is fixed at the grid edge in the lab frame");
  if (bottomOpen && reader.has("gas.grid_bottom"))
    throw reader.error("gas.grid_bottom", "not with boundary.bottom = \"pressure\"", "the open end is the grid edge");
  for (int f = kLeft; f <= kBack; ++f)
    if (gas.boundary[f].type == GasBoundary::Inflow)
      throw reader.error(std::string("gas.boundary.") + kFaceNames[f], "wall | no-slip | pressure in the lab frame",
                         "side inflow through cells cut by a plate is not handled in the lab frame");
  // the smallest gap between the plates over a period
  const double gap = model.box.size.z - (gas.bottomMoves != gas.topMoves ? A : 0.0);
  if (!bottomOpen && !topOpen && gap < 2 * h)
    throw reader.error("gas.cells", "cells lower than half the smallest plate gap " + formatNumber(gap) + " m",
                       "the plates must stay two cells apart");
}

}  // namespace

void compileGas(SceneReader& reader, Model& model) {
  GasModel& gas = model.gas;
  gas = GasModel{};
  const bool enabled = reader.boolean("gas.enabled", reader.has("gas"));
  gas.initialPressure = reader.number("gas.pressure", 101325, Range::closed(0, 1e8, "Pa"));
  // below 1 Pa the gas density underflows the solver's checks: 0 is the way to ask for vacuum
  if (gas.initialPressure > 0 && gas.initialPressure < kMinGasPressure)
    throw reader.error("gas.pressure", "0 (vacuum) or [1, 1e8] Pa", "pressure " + formatNumber(gas.initialPressure) + " Pa is not a gas");
  gas.viscosity = reader.number("gas.viscosity", 1.8e-5, Range::closed(1e-7, 1, "Pa s"));
  gas.molarMass = reader.number("gas.molar_mass", 28.8e-3, Range::closed(1e-4, 1, "kg/mol"));
  gas.temperature = reader.number("gas.temperature", 293.15, Range::closed(1, 1e4, "K"));
  gas.timeStep = reader.number("gas.time_step", 2.5e-5, Range::positive(1e-2, "s"));
  gas.requestedTimeStep = gas.timeStep;
  gas.timeStepGiven = reader.has("gas.time_step");
  gas.massDefectTolerance = reader.number("gas.tolerance", 1e-9, Range{0, 1e-3, true, false, ""});
  // eq. 2.38 in cells a lab-frame plate has nearly emptied (eps < 1e-3)
  gas.nearlyEmptyTolerance = reader.number("gas.tolerance_nearly_empty", 1e-6, Range{0, 1e-3, true, false, ""});
  gas.maxPressureIterations = reader.integer("gas.max_iterations", 50, Range::closed(1, 1000));
  gas.minVoidFraction = reader.number("gas.min_void_fraction", 0.05, Range::closed(1e-3, 0.5));
  gas.closure = reader.choice("gas.closure", "ergun-wen-yu", {"ergun-wen-yu", "beetstra"}) == "beetstra"
                    ? DragClosure::Beetstra
                    : DragClosure::ErgunWenYu;

  // frame of the grid (§2.3.1) and, in the lab frame, which plates move with the vibration
  gas.frame = reader.choice("gas.frame", "box", {"box", "lab"}) == "lab" ? GasFrame::Lab : GasFrame::Box;
  const std::string moving = reader.choice("gas.moving_walls", "both", {"both", "bottom", "top", "none"});
  if (!gas.labFrame() && moving != "both")
    throw reader.error("gas.moving_walls", "\"both\" with gas.frame = \"box\"",
                       "the box frame vibrates the whole box; a piston or a fixed wall needs gas.frame = \"lab\"");
  gas.bottomMoves = gas.labFrame() ? moving == "both" || moving == "bottom" : true;
  gas.topMoves = gas.labFrame() ? moving == "both" || moving == "top" : true;

  // lab frame: the grid spans the lowest bottom-plate position to the highest top-plate position
  // (a fixed plate stays at the mean position z = A of eq. 2.22)
  const Vec3 L = model.box.size;
  const double A = model.vibration.amplitude;
  const double lowestBottom = gas.bottomMoves ? 0.0 : A, highestTop = L.z + (gas.topMoves ? 2 * A : A);
  gas.gridBottom = 0;
  if (gas.labFrame()) {
    gas.gridBottom = reader.number("gas.grid_bottom", lowestBottom,
                                   Range::closed(lowestBottom - L.z, lowestBottom, "m (at or below the lowest plate position)"));
  } else if (reader.has("gas.grid_bottom")) {
    throw reader.error("gas.grid_bottom", "only with gas.frame = \"lab\"", "the box-frame grid starts at the box bottom");
  }
  const double gridHeight = gas.labFrame() ? highestTop - gas.gridBottom : L.z;

  // default grid: cells of about 3.3e-4 m (thesis §2.4.1), one cell deep (2-D gas)
  const std::vector<double> fallback = {std::fmax(1.0, std::round(L.x / 3.3e-4)), 1.0,
                                        std::fmax(1.0, std::round(gridHeight / 4.0e-4))};
  const std::vector<double> cells = reader.numbers("gas.cells", fallback, 3, Range::closed(1, 4096));
  if (cells[0] * cells[1] * cells[2] > kMaxGasCells)
    throw reader.error("gas.cells", "at most " + formatNumber(kMaxGasCells) + " cells in all",
                       formatNumber(cells[0] * cells[1] * cells[2]) + " gas cells are more than the solver holds");
  for (int d = 0; d < 3; ++d) {
    if (cells[d] != std::floor(cells[d])) throw reader.error("gas.cells", "integers >= 1", "cell counts must be integers");
    gas.cells[d] = static_cast<int>(cells[d]);
    gas.cellSize[d] = (d == 2 ? gridHeight : L[d]) / gas.cells[d];
  }

  for (int f = 0; f < 6; ++f) {
    const std::string key = std::string("gas.boundary.") + kFaceNames[f];
    GasFaceCondition& c = gas.boundary[f];
    c.type = boundaryFromName(reader.choice(key, "wall", {"wall", "no-slip", "inflow", "pressure"}));
    c.inflowVelocity = reader.number(key + "_velocity", 0, Range::closed(0, 100, "m/s"));
    c.pressure = reader.number(key + "_pressure", 0, Range::closed(0, 1e8, "Pa"));
    if (c.pressure > 0 && c.pressure < kMinGasPressure)
      throw reader.error(key + "_pressure", "0 (hydrostatic) or [1, 1e8] Pa", "pressure " + formatNumber(c.pressure) + " Pa is not a gas");
    if (c.inflowVelocity != 0 && c.type != GasBoundary::Inflow)
      throw reader.error(key + "_velocity", "only with " + key + " = \"inflow\"", "velocity given for a non-inflow face");
    if (c.pressure != 0 && c.type != GasBoundary::Pressure)
      throw reader.error(key + "_pressure", "only with " + key + " = \"pressure\"", "pressure given for a closed face");
    if (f == kFront || f == kBack) {
      if (gas.cells[1] == 1 && (c.type == GasBoundary::Inflow || c.type == GasBoundary::Pressure))
        throw reader.error(key, "wall | no-slip for a 2-D gas (gas.cells[1] == 1)", "open face in the 2-D direction");
    }
  }
  if (gas.labFrame()) checkLabFrame(reader, model);
  gas.enabled = enabled && gas.initialPressure > 0;
  if (gas.enabled && !(L.x > 0 && L.y > 0 && L.z > 0))
    throw reader.error("box.size", "> 0", "the gas grid needs a box with positive size");
}

}  // namespace vibrobed::sim
