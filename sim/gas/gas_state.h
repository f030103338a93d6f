// Evolving gas fields on the staggered grid (thesis fig. 2.3), box or lab frame (GasModel::frame).
// Empty when the gas is disabled. Cells are indexed c = i + nx (j + ny k); faces normal to d as in sim/gas/grid.h.
#pragma once
#include <array>
#include <vector>

#include "sim/vec3.h"

namespace vibrobed::sim {

struct GasState {
  std::vector<double> voidFraction;     // eps [-] (cells) computeVoidFraction, eq. 2.14
  std::vector<double> pressure;         // p [Pa] (cells) solveGas
  std::vector<double> density;          // rho_g [kg/m^3] (cells) solveGas, eq. 2.27
  std::vector<double> voidFractionOld;  // eps at the previous gas step [-] (cells) solveGas
  std::vector<double> wallFraction;     // eps_wall of each z layer at the time of voidFraction [-] (nz), eq. 2.32; 1 in the box frame
  std::vector<double> wallFractionOld;  // eps_wall at the previous gas step [-] (nz) solveGas
  std::array<std::vector<double>, 3> velocity;  // u_d [m/s] (faces normal to d) solveGas, in the frame of the grid
  std::array<std::vector<double>, 3> boundaryPressure;  // ghost p behind Pressure faces [Pa] (faces d) initGasState

  // coupling, written by mapDragToGrid (called from computeVoidFraction) once per DT
  std::array<std::vector<double>, 3> beta;       // sum_i W c'_i / V_face [kg/(m^3 s)] (faces d), eq. 2.42-2.43
  std::array<std::vector<double>, 3> betaVelocity;  // sum_i W c'_i v_i / V_face [N/m^3] (faces d)
  std::vector<double> dragCoefficient;  // c'_i: F_d = c'_i (u - v_i) [kg/s] (nParticles), eq. 2.11
  std::vector<Vec3> couplingPosition;   // particle position the weights were taken at [m] (nParticles)
  std::vector<Vec3> couplingVelocity;   // particle velocity of the exchange [m/s] (nParticles)
  std::vector<Vec3> particleForce;      // F_d - V_i grad p, applied each sub-step [N] (nParticles) addDragForces
  std::vector<Vec3> particleDrag;       // F_d alone [N] (nParticles) addDragForces
  bool particleForceStale = true;       // solveGas ran since particleForce was computed

  // statistics of the last gas step
  int pressureIterations = 0;           // [-] solveGas
  double maxMassDefect = 0;             // max |def / (eps rho)| at acceptance [-], eq. 2.38
  double initialMass = 0;               // gas mass at initGasState [kg]
  long long gasSteps = 0;               // [-]
};

}  // namespace vibrobed::sim
