// Scratch buffers of the gas solver (rebuildable, STYLE.md §1): momentum coefficients of the
// pressure-correction scheme and the sparse pressure system with its symbolic factorization.
#pragma once
#include <array>
#include <vector>

#include <Eigen/Sparse>

namespace vibrobed::sim {

// a face that carries mass (not a wall), with its cells; built once per grid
struct GasFlowFace {
  int d = 0, face = 0;        // direction and index among the faces normal to d
  int left = -1, right = -1;  // cells on the - / + side, -1 outside the box
  bool inflow = false;        // fixed velocity (else solved: interior or prescribed pressure)
  double area = 0;            // [m^2]
};

// per cell and direction, what a particle in it sees of the two faces normal to d
// (coupling, rebuilt from eps once per DT): weight factor eps_face / eps_cell and whether solved
struct GasCellCoupling {
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  bool solvedLo[3] = {false, false, false}, solvedHi[3] = {false, false, false};
};

struct GasWorkspace {
  std::vector<GasCellCoupling> cellCoupling;  // (cells) mapDragToGrid / addDragForces
  std::vector<GasFlowFace> flowFaces;    // every non-wall face, all directions
  // u_f = a_f - b_f (p_R - p_L) on every solved face (faces normal to d), eq. 2.26 discretized
  std::array<std::vector<double>, 3> a;  // [m/s]
  std::array<std::vector<double>, 3> b;  // [m^2 s/kg]
  std::array<std::vector<double>, 3> faceDensity;  // eps_f rho_f of the mass flux [kg/m^3]
  std::vector<double> divergence;        // div u per cell [1/s]
  std::vector<double> massOld;           // (eps rho)^n per cell [kg/m^3]
  std::vector<double> defect;            // def_c of eq. 2.38 [kg/m^3]
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::SparseMatrix<double> matrix;    // d def / d p (symmetric positive definite)
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  Eigen::VectorXd rhs, correction;
  bool patternAnalyzed = false;
  double seconds = 0;                    // wall time in solveGas [s], for the cells/s figure
  long long cellUpdates = 0;             // cells x gas steps done in `seconds`
};

}  // namespace vibrobed::sim
