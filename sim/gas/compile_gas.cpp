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
  gas.maxPressureIterations = reader.integer("gas.max_iterations", 50, Range::closed(1, 1000));
  gas.minVoidFraction = reader.number("gas.min_void_fraction", 0.05, Range::closed(1e-3, 0.5));
  gas.closure = reader.choice("gas.closure", "ergun-wen-yu", {"ergun-wen-yu", "beetstra"}) == "beetstra"
                    ? DragClosure::Beetstra
                    : DragClosure::ErgunWenYu;

  // default grid: cells of about 3.3e-4 m (thesis §2.4.1), one cell deep (2-D gas)
  const Vec3 L = model.box.size;
  const std::vector<double> fallback = {std::fmax(1.0, std::round(L.x / 3.3e-4)), 1.0,
                                        std::fmax(1.0, std::round(L.z / 4.0e-4))};
  const std::vector<double> cells = reader.numbers("gas.cells", fallback, 3, Range::closed(1, 4096));
  if (cells[0] * cells[1] * cells[2] > kMaxGasCells)
    throw reader.error("gas.cells", "at most " + formatNumber(kMaxGasCells) + " cells in all",
                       formatNumber(cells[0] * cells[1] * cells[2]) + " gas cells are more than the solver holds");
  for (int d = 0; d < 3; ++d) {
    if (cells[d] != std::floor(cells[d])) throw reader.error("gas.cells", "integers >= 1", "cell counts must be integers");
    gas.cells[d] = static_cast<int>(cells[d]);
    gas.cellSize[d] = L[d] / gas.cells[d];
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
  gas.enabled = enabled && gas.initialPressure > 0;
  if (gas.enabled && !(L.x > 0 && L.y > 0 && L.z > 0))
    throw reader.error("box.size", "> 0", "the gas grid needs a box with positive size");
}

}  // namespace vibrobed::sim
