// Scratch buffers of the gas solver (rebuildable, STYLE.md §1): momentum coefficients of the
// pressure-correction scheme and the sparse pressure system with its symbolic factorization.
#pragma once
#include <array>
#include <memory>
#include <vector>

#include <Eigen/Sparse>

#include "sim/vec3.h"

namespace vibrobed::sim {

// a face that carries mass (not a wall), with its cells; built once per grid
struct GasFlowFace {
  int d = 0, face = 0;        // direction and index among the faces normal to d
  int left = -1, right = -1;  // cells on the - / + side, -1 outside the box
  bool inflow = false;        // fixed velocity (else solved: interior or prescribed pressure)
  double area = 0;            // [m^2]
  double fraction = 1;        // part of DT the face carries flux: < 1 into a cell added this step (fig. 2.6)
};

// per cell, what a particle in it sees (coupling, rebuilt once per DT from the gas fields)
struct GasCellCoupling {
  double eps = 1, rho = 0;     // clamped eps [-], rho_g [kg/m^3]
  Vec3 velocity;               // interstitial gas velocity at the cell [m/s] (see coupling/drag.cpp)
  Vec3 pressureGradient;       // [Pa/m]
  int faceLo[3] = {0, 0, 0};   // index of the face normal to d below the cell (the one above: + stride)
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};  // eps_face / eps_cell of the two faces
  bool solvedLo[3] = {false, false, false}, solvedHi[3] = {false, false, false};
  // twice the share of the cell's particles given to the face below / above: 1 in an uncut cell,
  // in a cell cut by a lab-frame plate the shares of its gas region (eqs. 2.44-2.46)
  double twiceShareLo[3] = {1, 1, 1}, twiceShareHi[3] = {1, 1, 1};
};

// volume weights particle -> cells (eq. 2.14) in CSR form, from the positions of the last
// computeVoidFraction (GasState::couplingPosition)
struct GasParticleWeights {
  std::vector<int> start;      // (nParticles + 1)
  std::vector<int> cell;       // (entries)
  std::vector<double> weight;  // (entries) sum per particle = 1
};

// Eigen's LDLT cannot be copied; a copied or reset workspace starts with no factorization
struct PressureSolver {
  std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> ldlt;
  PressureSolver() = default;
  PressureSolver(const PressureSolver&) {}
  PressureSolver(PressureSolver&&) noexcept = default;
  PressureSolver& operator=(const PressureSolver&) {
    ldlt.reset();
    return *this;
  }
  PressureSolver& operator=(PressureSolver&&) noexcept = default;
};

struct GasWorkspace {
  std::vector<GasCellCoupling> cellCoupling;  // (cells) mapDragToGrid / addDragForces
  GasParticleWeights particleWeights;         // computeVoidFraction
  std::vector<GasFlowFace> flowFaces;    // every non-wall face, all directions (lab frame: rebuilt each step)
  std::vector<char> labPattern;          // lab frame: active layers the factorization was analysed for
  // u_f = a_f - b_f (p_R - p_L) on every solved face (faces normal to d), eq. 2.26 discretized
  std::array<std::vector<double>, 3> a;  // [m/s]
  std::array<std::vector<double>, 3> b;  // [m^2 s/kg]
  std::array<std::vector<double>, 3> faceDensity;  // eps_f rho_f of the mass flux [kg/m^3]
  std::vector<double> divergence;        // div u per cell [1/s]
  std::vector<double> massOld;           // (eps rho)^n per cell [kg/m^3]
  std::vector<double> defect;            // def_c of eq. 2.38 [kg/m^3]
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::SparseMatrix<double> matrix;    // d def / d p (symmetric positive definite)
  PressureSolver solver;                 // symbolic analysis once per grid, numeric each iteration
  Eigen::VectorXd rhs, correction;
  double seconds = 0;                    // wall time in solveGas [s], for the cells/s figure
  long long cellUpdates = 0;             // cells x gas steps done in `seconds`
};

}  // namespace vibrobed::sim
