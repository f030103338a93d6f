// Gas phase: volume-averaged compressible Navier-Stokes on the staggered grid, box frame
// (thesis eqs. 2.25-2.28), pressure correction with the mass-defect criterion of eq. 2.38.
#pragma once
#include "sim/model.h"
#include "sim/state.h"
#include "sim/workspace.h"

namespace vibrobed::sim {

// Sizes every GasState array for model.gas (eps = 1, u = 0, p = 0). No-op when the gas is off.
void allocateGasState(const Model& model, GasState& gas);

// Hydrostatic pressure for eps = gas.voidFraction at rest in the box at time state.time, with
// p = gas.initialPressure in the lowest cells; ghost pressures of Pressure faces. Sets the mass.
void setHydrostaticGas(const Model& model, State& state);

// Advances the gas over [state.time - DT, state.time]: call it after the particle sub-steps
// have advanced state.time by DT. Uses eps (computeVoidFraction) and the drag coefficients
// mapped to the faces (mapDragToGrid); throws Instability if eq. 2.38 does not converge.
void solveGas(const Model& model, State& state, Workspace& work);

// sum eps rho V over the cells [kg]
double gasMass(const Model& model, const State& state);

// lab-frame gas velocity at the centre of a cell: face average plus the box velocity [m/s]
Vec3 labGasVelocity(const Model& model, const State& state, int cell);
// lab-frame u_z on the z face (i, j, k) [m/s]
double labFaceVelocityZ(const Model& model, const State& state, int i, int j, int k);

// mean gas pressure at the bottom plate: from the lowest cells by the momentum balance of the half
// cell below their centres (gas weight, drag reaction on the bottom faces) [Pa]
double bottomPressure(const Model& model, const State& state);
// mean pressure of the highest cell layer [Pa]
double topPressure(const Model& model, const State& state);

// stats hook (stats.csv): one row per output interval
struct GasStats {
  double mass = 0;                // [kg]
  double relativeMassChange = 0;  // (m - m0) / m0 [-]
  int pressureIterations = 0;     // of the last gas step [-]
  double maxMassDefect = 0;       // max |def / (eps rho)| at acceptance, eq. 2.38 [-]
  double bedPressureDrop = 0;     // bottomPressure - topPressure [Pa]
  double cellsPerSecond = 0;      // gas cell updates per wall second in solveGas [1/s]
};
GasStats gasStats(const Model& model, const State& state, const Workspace& work);

}  // namespace vibrobed::sim
