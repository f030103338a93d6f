// Immutable gas-phase parameters of a Model (thesis §2.2.8, §2.3.4): grid, gas properties,
// boundary flags per box face, drag closure and the pressure-iteration tolerance of eq. 2.38.
#pragma once
#include <array>

namespace vibrobed::sim {

constexpr double kGasConstant = 8.314462618;  // R [J/(mol K)], eq. 2.27

// Boundary flag of one box face (the thesis' flag matrix, §2.3.4).
enum class GasBoundary {
  FreeSlipWall,  // flag 2: no normal flow, zero tangential stress (default)
  NoSlipWall,    // flag 3: no normal flow, zero tangential velocity
  Inflow,        // flag 4: prescribed superficial velocity into the box (gas distributor)
  Pressure,      // flag 5: prescribed pressure (porous gauze open to the ambient)
};

enum class DragClosure { ErgunWenYu, Beetstra };  // eq. 2.12 | eq. 2.13

// Frame of the gas grid (thesis §2.3.1): fixed to the vibrating box (the equations carry -a_box),
// or fixed in the laboratory with the horizontal walls moving through it (§2.3.2-2.3.4).
enum class GasFrame { Box, Lab };

// Box faces in the order of GasModel::boundary.
enum GasFace { kLeft = 0, kRight = 1, kFront = 2, kBack = 3, kBottom = 4, kTop = 5 };  // x-, x+, y-, y+, z-, z+

struct GasFaceCondition {
  GasBoundary type = GasBoundary::FreeSlipWall;
  double inflowVelocity = 0;  // U [m/s] superficial velocity into the box (Inflow only)
  double pressure = 0;        // p_bc [Pa] ambient pressure (Pressure only)
};

struct GasModel {
  bool enabled = false;  // false: vacuum, no grid, no gas stages (issue: skip what a scene does not need)

  // grid: cell-centred p, eps, rho; face-centred velocities (fig. 2.3). 2-D gas when ny == 1.
  std::array<int, 3> cells{1, 1, 1};       // nx, ny, nz [-]
  std::array<double, 3> cellSize{1, 1, 1};  // DX, DY, DZ [m] = box size / cells
  bool planarWhenOneCellDeep = true;       // the 2-D path (no y terms) when ny == 1; false only to
                                           // measure what that skip saves (`vibrobed bench skipping`)
  bool twoDimensional() const { return planarWhenOneCellDeep && cells[1] == 1; }
  int nCells() const { return cells[0] * cells[1] * cells[2]; }
  double cellVolume() const { return cellSize[0] * cellSize[1] * cellSize[2]; }

  // gas properties
  double molarMass = 28.8e-3;     // M_g [kg/mol], eq. 2.27
  double temperature = 293.15;    // T [K], eq. 2.27 (isothermal)
  double viscosity = 1.8e-5;      // mu_g [Pa s], eq. 2.28 (bulk viscosity lambda_g = 0)
  double initialPressure = 101325;  // p0 [Pa] at the bottom of the box at t = 0
  double densityPerPressure() const { return molarMass / (kGasConstant * temperature); }  // rho/p [s^2/m^2]

  double timeStep = 2.5e-5;       // DT [s], flow-field update interval (the guard may shorten it)
  double requestedTimeStep = 2.5e-5;  // gas.time_step as given, or the default [s]
  bool timeStepGiven = false;     // true: the guard refuses an unsafe DT instead of shortening it
  std::array<GasFaceCondition, 6> boundary{};  // indexed by GasFace
  DragClosure closure = DragClosure::ErgunWenYu;
  double massDefectTolerance = 1e-9;  // epsilon of eq. 2.38 [-]
  int maxPressureIterations = 50;     // Instability beyond this
  double minVoidFraction = 0.05;      // floor of eps in the gas equations [-]

  // lab frame (§2.3): the grid spans [gridBottom, gridBottom + nz DZ] in the lab; the bottom and/or
  // top plate follow the vibration z_box(t) (eq. 2.22) and cut the cell layer they are in
  GasFrame frame = GasFrame::Box;
  bool bottomMoves = true, topMoves = true;  // which horizontal walls move with the vibration
  double gridBottom = 0;                     // lab z of the lowest grid face [m]
  double nearlyEmptyTolerance = 1e-6;        // epsilon of eq. 2.38 in cells with eps < 1e-3 [-]
  bool labFrame() const { return frame == GasFrame::Lab; }
};

}  // namespace vibrobed::sim
