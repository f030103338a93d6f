// Gas flow solver, thesis §2.2.8 (eqs. 2.25-2.28) and eq. 2.38, in the frame of the vibrating box.
//
// Design note (one gas step DT, backward Euler in p and in the drag, explicit elsewhere):
//  1. momentum on every solved face f normal to d (eq. 2.26, velocity form, box frame):
//       eps_f rho_f (u_f' - u_f)/DT = -eps_f dp'/dx_d - beta_f u_f' + betaVelocity_f
//                                     + eps_f [-rho_f (u.grad) u_d + mu (lap u_d + 1/3 d_d div u)]
//                                     + eps_f rho_f (g_d - abar_d)
//     gives u_f' = a_f - b_f (p'_R - p'_L). abar = (v_box(t) - v_box(t - DT)) / DT, the exact
//     mean box acceleration over the step, so a gas at rest in the lab stays at rest.
//  2. continuity (eq. 2.25) per cell, def_c = eps' rho' - (eps rho) + DT/V sum_f +-A eps_f rho_f u_f'.
//     Newton-Picard on p: J dp = -def, J symmetric positive definite (rho_f lagged one
//     iteration), Eigen SimplicialLDLT with the symbolic factorization kept in the workspace.
//     Accepted when max |def_c| / (eps rho)_c < tolerance (eq. 2.38), after at least one solve
//     (skipping it would make the step explicit in p and acoustically unstable).
//  3. the accepted fluxes update eps rho conservatively, and p = rho R T / M (eq. 2.27), so the
//     gas mass in a closed box changes only by round-off, whatever the tolerance.
//
// Lab frame (§2.3, GasModel::frame): the grid is fixed, body acceleration g, and the plates cut
// the layer they are in (sim/gas/moving_walls.cpp: eps with the wall volume, cell removal and
// addition, ghost velocities). Changes to the scheme above:
//  * eps = eps_wall eps_em (eqs. 2.30-2.33); the mass flux through a z face and the z momentum use
//    the emulsion eps_em (the horizontal faces stay open, figs. 2.4-2.5), x/y faces use eps
//    (their area is cut); the drag on a z face is per emulsion volume, beta_f / eps_stagg,wall
//    (eqs. 2.44-2.46, the shares in coupling/drag.cpp);
//  * an inflow plate is a mass source rho U A in the lowest gas cell (U relative to the plate);
//  * wall cells are out of the system (a row p = const); eq. 2.38 is relaxed to
//    nearlyEmptyTolerance in cells with eps < 1e-3.
#include "sim/gas/flow_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "sim/errors.h"
#include "sim/gas/grid.h"
#include "sim/gas/moving_walls.h"
#include "sim/vibration.h"

namespace vibrobed::sim {

namespace {

struct FaceCells {
  int left = -1, right = -1;  // cells on the - and + side along d; -1 outside the box
};

FaceCells cellsOfFace(const GasGrid& g, int d, std::array<int, 3> ijk) {
  FaceCells fc;
  const int id = ijk[d];
  if (id > 0) {
    auto l = ijk;
    l[d] = id - 1;
    fc.left = g.cell(l);
  }
  if (id < g.n[d]) fc.right = g.cell(ijk);
  return fc;
}

// lab-frame context of the momentum stencils: which layers hold gas, how fast the side walls move
struct LabStencil {
  const std::vector<char>* active = nullptr;  // per z layer; null in the box frame
  double sideWallVelocity = 0;                // v_z of the side walls [m/s] (rigid box: v_box)
};

// ghost rule for a tangential neighbour of u_d across the box face normal to e: no-slip mirrors
// the velocity about the wall's (eq. 2.35; zero in the box frame), every other face type has zero
// gradient (free slip). In the lab frame a layer without gas is behind the bottom or top plate.
double tangentialNeighbour(const GasModel& gas, const std::vector<double>& u, const GasGrid& g, int d,
                           std::array<int, 3> ijk, int e, int step, const LabStencil& lab = {}) {
  const double self = u[g.face(d, ijk)];
  const int ie = ijk[e] + step;
  const bool behindPlate = lab.active && e == 2 && ie >= 0 && ie < g.n[e] && !(*lab.active)[ie];
  if (ie < 0 || ie >= g.n[e] || behindPlate) {
    const GasBoundary type = gas.boundary[2 * e + (step < 0 ? 0 : 1)].type;
    if (type != GasBoundary::NoSlipWall) return self;
    const double wall = lab.active && d == 2 && e != 2 ? lab.sideWallVelocity : 0.0;  // eq. 2.35
    return lab.active ? 2 * wall - self : -self;
  }
  ijk[e] = ie;
  return u[g.face(d, ijk)];
}

// normal neighbour of u_d along d; beyond the outermost face: zero gradient
double normalNeighbour(const std::vector<double>& u, const GasGrid& g, int d, std::array<int, 3> ijk, int step) {
  const int id = ijk[d] + step;
  if (id < 0 || id > g.n[d]) return u[g.face(d, ijk)];
  ijk[d] = id;
  return u[g.face(d, ijk)];
}

template <class F>
void forEachFace(const GasGrid& g, int d, F&& f) {
  const auto e = g.faceExtent(d);
  for (int k = 0; k < e[2]; ++k)
    for (int j = 0; j < e[1]; ++j)
      for (int i = 0; i < e[0]; ++i) f(std::array<int, 3>{i, j, k}, g.face(d, i, j, k));
}

double clampedVoidFraction(const GasModel& gas, double eps) { return std::max(eps, gas.minVoidFraction); }

// velocity of component e interpolated to the centre of the d face (e != d): mean of the four
// e faces around it, using the interior cell only when the face is on the box boundary.
double interpolatedVelocity(const GasState& s, const GasGrid& g, int d, std::array<int, 3> ijk, int e) {
  double sum = 0;
  int count = 0;
  for (int side = -1; side <= 0; ++side) {
    auto c = ijk;
    c[d] += side;
    if (c[d] < 0 || c[d] >= g.n[d]) continue;
    for (int up = 0; up <= 1; ++up) {
      auto f = c;
      f[e] += up;
      sum += s.velocity[e][g.face(e, f)];
      ++count;
    }
  }
  return count ? sum / count : 0.0;
}

}  // namespace

void allocateGasState(const Model& model, GasState& s) {
  if (!model.gas.enabled) return;
  const GasGrid g(model.gas);
  const int nc = g.nCells();
  s.voidFraction.assign(nc, 1.0);
  s.voidFractionOld.assign(nc, 1.0);
  s.pressure.assign(nc, model.gas.initialPressure);
  s.density.assign(nc, model.gas.initialPressure * model.gas.densityPerPressure());
  for (int d = 0; d < 3; ++d) {
    s.velocity[d].assign(g.nFaces(d), 0.0);
    s.boundaryPressure[d].assign(g.nFaces(d), 0.0);
    s.beta[d].assign(g.nFaces(d), 0.0);
    s.betaVelocity[d].assign(g.nFaces(d), 0.0);
  }
  s.wallFraction.assign(g.n[2], 1.0);
  s.wallFractionOld.assign(g.n[2], 1.0);
}

void setHydrostaticGas(const Model& model, State& state) {
  const GasModel& gas = model.gas;
  if (!gas.enabled) return;
  const GasGrid g(gas);
  GasState& s = state.gas;
  const double kappa = gas.densityPerPressure();
  const bool lab = gas.labFrame();
  // lab frame: p0 in the lowest gas layer, eps at the wall position of state.time
  int k0 = 0;
  if (lab) {
    updateWallFractions(model, state);
    while (k0 + 1 < g.n[2] && !layerActive(s.wallFraction[k0])) ++k0;
  }
  // discrete balance of step 1 with u = 0: p_{k+1} - p_k = DZ rho_f (g_z - a_z), rho_f = kappa (p_k + p_{k+1}) / 2
  const double gz = model.gravity.z - boxMotionAt(model.vibration, state.time).a;
  const double q = 0.5 * g.h[2] * kappa * gz;
  const double ratio = (1 + q) / (1 - q);
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const int c = g.cell(i, j, k);
        s.pressure[c] = gas.initialPressure * std::pow(ratio, k - k0);
        s.density[c] = kappa * s.pressure[c];
      }
  // ghost pressures: top and bottom continue the profile unless given; side faces take their row
  for (int d = 0; d < 3; ++d) {
    forEachFace(g, d, [&](std::array<int, 3> ijk, int f) {
      if (faceKind(gas, d, ijk[d]) != FaceKind::Pressure) return;
      const int side = ijk[d] == 0 ? 0 : 1;
      const double given = gas.boundary[2 * d + side].pressure;
      double p;
      if (d == 2) p = gas.initialPressure * std::pow(ratio, (side == 0 ? -1 : g.n[2]) - k0);
      else p = gas.initialPressure * std::pow(ratio, ijk[2] - k0);
      s.boundaryPressure[d][f] = given > 0 ? given : p;
    });
  }
  if (lab) {
    // the gas moves with the plates: u_z linear between them (uniform in a rigid box), the plate
    // velocity plus the inflow through an open end; the plates' mean velocities over the coming
    // gas step, which continuity will give the first step (no start-up pulse)
    const double DT = gas.timeStep;
    const PlatePositions now = platePositionsAt(model, state.time), next = platePositionsAt(model, state.time + DT);
    const double vb = (next.bottom - now.bottom) / DT, vt = (next.top - now.top) / DT;
    const GasBoundary bottom = gas.boundary[kBottom].type, top = gas.boundary[kTop].type;
    const double inflow = bottom == GasBoundary::Inflow ? gas.boundary[kBottom].inflowVelocity : 0.0;
    forEachFace(g, 2, [&](std::array<int, 3> ijk, int f) {
      const double z = std::clamp(ijk[2] * g.h[2], now.bottom, now.top);
      double u = vb + (vt - vb) * (z - now.bottom) / (now.top - now.bottom);
      if (top == GasBoundary::Pressure) u = vb;
      if (bottom == GasBoundary::Pressure) u = vt;
      s.velocity[2][f] = u + inflow;
    });
    s.wallFractionOld = s.wallFraction;
  } else {
    s.wallFraction.assign(g.n[2], 1.0);
    s.wallFractionOld = s.wallFraction;
  }
  s.voidFractionOld = s.voidFraction;
  if (lab) {
    const int layer = g.n[0] * g.n[1];
    for (int c = 0; c < g.nCells(); ++c)
      if (!layerActive(s.wallFraction[c / layer])) s.voidFractionOld[c] = 0;  // wall cells hold no gas
  }
  s.initialMass = gasMass(model, state);
}

void solveGas(const Model& model, State& state, Workspace& work) {
  const auto wallStart = std::chrono::steady_clock::now();
  const GasModel& gas = model.gas;
  const GasGrid g(gas);
  GasState& s = state.gas;
  GasWorkspace& w = work.gas;
  const int nc = g.nCells(), layer = g.n[0] * g.n[1];
  const double DT = gas.timeStep, kappa = gas.densityPerPressure(), V = g.volume(), mu = gas.viscosity;
  const bool twoD = gas.twoDimensional(), lab = gas.labFrame();
  const double vNew = boxMotionAt(model.vibration, state.time).v;
  const double vOld = boxMotionAt(model.vibration, state.time - DT).v;
  // box frame: g - abar; lab frame: g (the walls move instead)
  const Vec3 bodyAcceleration = lab ? model.gravity : model.gravity - Vec3{0, 0, (vNew - vOld) / DT};

  // old mass per volume (lab frame: with the cell changes of the step) and the clamped eps
  LabStep ls;
  std::vector<double> eps(nc), em;  // eps of eq. 2.30 and, lab frame, eps_em of eq. 2.33 (clamped)
  std::vector<char> cellActive(nc, 1);
  LabStencil stencil;
  if (lab) {
    beginLabStep(model, state, DT, w.massOld, ls);
    em.resize(nc);
    for (int c = 0; c < nc; ++c) {
      const int k = c / layer;
      cellActive[c] = ls.active[k];
      const double open = ls.open[k];
      em[c] = clampedVoidFraction(gas, cellActive[c] ? std::min(s.voidFraction[c] / open, 1.0) : 1.0);
      eps[c] = cellActive[c] ? open * em[c] : 1.0;  // wall cells: 1, never read (they carry no flux)
    }
    stencil.active = &ls.active;
    stencil.sideWallVelocity = gas.bottomMoves && gas.topMoves ? 0.5 * (vNew + vOld) : 0.0;
  } else {
    w.massOld.resize(nc);
    for (int c = 0; c < nc; ++c) {
      w.massOld[c] = s.voidFractionOld[c] * s.density[c];
      eps[c] = clampedVoidFraction(gas, s.voidFraction[c]);
    }
  }
  w.divergence.assign(nc, 0.0);
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        double div = 0;
        for (int d = 0; d < 3; ++d) {
          std::array<int, 3> lo{i, j, k}, hi{i, j, k};
          hi[d] += 1;
          div += (s.velocity[d][g.face(d, hi)] - s.velocity[d][g.face(d, lo)]) / g.h[d];
        }
        w.divergence[g.cell(i, j, k)] = div;
      }

  // what a face is in this step: the static flags, or in the lab frame the plates' positions
  auto kindOf = [&](int d, const std::array<int, 3>& ijk) {
    if (!lab) return faceKind(gas, d, ijk[d]);
    if (d != 2) return ls.active[ijk[2]] ? faceKind(gas, d, ijk[d]) : FaceKind::Wall;
    switch (ls.zRole[ijk[2]]) {
      case ZFaceRole::Solved: return ijk[2] == 0 || ijk[2] == g.n[2] ? FaceKind::Pressure : FaceKind::Interior;
      case ZFaceRole::Inflow: return FaceKind::Inflow;
      default: return FaceKind::Wall;
    }
  };
  // the cells of a face that take part in the update (-1: outside or a wall cell)
  auto activeCells = [&](int d, const std::array<int, 3>& ijk) {
    FaceCells fc = cellsOfFace(g, d, ijk);
    if (fc.left >= 0 && !cellActive[fc.left]) fc.left = -1;
    if (fc.right >= 0 && !cellActive[fc.right]) fc.right = -1;
    return fc;
  };

  // 1. momentum: u_f = a_f - b_f (p_R - p_L) on solved faces, fixed velocities elsewhere
  for (int d = 0; d < 3; ++d) {
    w.a[d].assign(g.nFaces(d), 0.0);
    w.b[d].assign(g.nFaces(d), 0.0);
    w.faceDensity[d].assign(g.nFaces(d), 0.0);
    const std::vector<double>& u = s.velocity[d];
    // the void fraction of the mass flux and momentum: eps_em through z faces in the lab frame
    const std::vector<double>& epsFlux = lab && d == 2 ? em : eps;
    forEachFace(g, d, [&](std::array<int, 3> ijk, int f) {
      const FaceKind kind = kindOf(d, ijk);
      const FaceCells fc = activeCells(d, ijk);
      if (kind == FaceKind::Wall) return;
      if (kind == FaceKind::Inflow) {
        const int c = fc.left >= 0 ? fc.left : fc.right;
        const double U = gas.boundary[2 * d + (fc.left < 0 ? 0 : 1)].inflowVelocity;
        if (lab) {  // a source rho U A into the lowest gas cell: U relative to the moving plate
          w.a[d][f] = U;
          w.faceDensity[d][f] = 1;
          return;
        }
        w.a[d][f] = (fc.left < 0 ? U : -U) / eps[c];  // interstitial; eps u = superficial U
        w.faceDensity[d][f] = eps[c];                  // times rho in the flux, see below
        return;
      }
      const double ghostRho = kappa * s.boundaryPressure[d][f];
      const double epsF = fc.left < 0 ? epsFlux[fc.right] : fc.right < 0 ? epsFlux[fc.left] : 0.5 * (epsFlux[fc.left] + epsFlux[fc.right]);
      const double rhoF = 0.5 * ((fc.left < 0 ? ghostRho : s.density[fc.left]) + (fc.right < 0 ? ghostRho : s.density[fc.right]));
      const double divL = fc.left < 0 ? w.divergence[fc.right] : w.divergence[fc.left];
      const double divR = fc.right < 0 ? w.divergence[fc.left] : w.divergence[fc.right];
      // explicit advection (first-order upwind) and viscous stress, eq. 2.28 with lambda_g = 0
      double advection = 0, laplacian = 0;
      for (int e = 0; e < 3; ++e) {
        if (e == 1 && twoD) continue;
        const double lo = e == d ? normalNeighbour(u, g, d, ijk, -1) : tangentialNeighbour(gas, u, g, d, ijk, e, -1, stencil);
        const double hi = e == d ? normalNeighbour(u, g, d, ijk, +1) : tangentialNeighbour(gas, u, g, d, ijk, e, +1, stencil);
        const double ue = e == d ? u[f] : interpolatedVelocity(s, g, d, ijk, e);
        advection += ue * (ue > 0 ? (u[f] - lo) : (hi - u[f])) / g.h[e];
        laplacian += (hi - 2 * u[f] + lo) / (g.h[e] * g.h[e]);
      }
      const double explicitTerms = epsF * (-rhoF * advection + mu * (laplacian + (divR - divL) / (3 * g.h[d])));
      if (lab && d == 2) {
        // drag per emulsion volume of the staggered cell, eqs. 2.44-2.46
        const double perEmulsion = 1 / ls.stagOpen[ijk[2]];
        const double D = epsF * rhoF / DT + s.beta[d][f] * perEmulsion;
        w.a[d][f] = (epsF * rhoF * u[f] / DT + explicitTerms + epsF * rhoF * bodyAcceleration[d] +
                     s.betaVelocity[d][f] * perEmulsion) / D;
        w.b[d][f] = epsF / (g.h[d] * D);
        w.faceDensity[d][f] = epsF;
        return;
      }
      const double D = epsF * rhoF / DT + s.beta[d][f];
      w.a[d][f] = (epsF * rhoF * u[f] / DT + explicitTerms + epsF * rhoF * bodyAcceleration[d] + s.betaVelocity[d][f]) / D;
      w.b[d][f] = epsF / (g.h[d] * D);
      w.faceDensity[d][f] = epsF;
    });
  }

  // the faces that carry mass and the matrix pattern: once per grid, in the lab frame each step
  // (the symbolic factorization again when the set of gas layers changed)
  if (w.matrix.rows() != nc) {
    w.matrix.resize(nc, nc);
    w.solver.ldlt.reset();
    w.flowFaces.clear();
  }
  if (lab && w.labPattern != ls.active) {
    w.labPattern = ls.active;
    w.solver.ldlt.reset();
  }
  if (w.flowFaces.empty() || lab) {
    w.flowFaces.clear();
    for (int d = 0; d < 3; ++d)
      forEachFace(g, d, [&](std::array<int, 3> ijk, int f) {
        const FaceKind kind = kindOf(d, ijk);
        if (kind == FaceKind::Wall) return;
        const FaceCells fc = activeCells(d, ijk);
        GasFlowFace ff{d, f, fc.left, fc.right, kind == FaceKind::Inflow, g.area(d)};
        if (lab && d == 2) ff.fraction = ls.zFraction[ijk[2]];
        if (lab && ff.inflow && ls.added > 0 && !ls.activeOld[ijk[2]] && ijk[2] + 1 < g.n[2]) {
          // the inflow plate uncovered this layer during the step (fig. 2.6): the new cell takes
          // the inflow for the part of DT it existed, the cell above it for the rest
          const double part = ls.zFraction[ijk[2] + 1];
          ff.fraction = part;
          GasFlowFace rest = ff;
          rest.right = g.cell(ijk[0], ijk[1], ijk[2] + 1);
          rest.fraction = 1 - part;
          w.flowFaces.push_back(rest);
        }
        w.flowFaces.push_back(ff);
      });
  }

  // face velocity and mass flux rate [kg/s] for the pressure iterate p
  auto faceFlux = [&](const GasFlowFace& ff, const std::vector<double>& p, double& uOut) {
    const int d = ff.d, f = ff.face;
    if (ff.inflow) {
      uOut = w.a[d][f];
      return ff.area * w.faceDensity[d][f] * kappa * p[ff.left >= 0 ? ff.left : ff.right] * uOut * ff.fraction;
    }
    const double pl = ff.left < 0 ? s.boundaryPressure[d][f] : p[ff.left];
    const double pr = ff.right < 0 ? s.boundaryPressure[d][f] : p[ff.right];
    uOut = w.a[d][f] - w.b[d][f] * (pr - pl);
    return ff.area * w.faceDensity[d][f] * kappa * 0.5 * (pl + pr) * uOut * ff.fraction;
  };
  auto computeDefect = [&](const std::vector<double>& p, std::vector<double>& def) {
    def.resize(nc);
    for (int c = 0; c < nc; ++c) def[c] = cellActive[c] ? eps[c] * kappa * p[c] - w.massOld[c] : 0.0;
    for (const GasFlowFace& ff : w.flowFaces) {
      double uf;
      const double flux = faceFlux(ff, p, uf) * DT / V;
      if (ff.left >= 0) def[ff.left] += flux;
      if (ff.right >= 0) def[ff.right] -= flux;
    }
  };

  // 2. pressure iterations until eq. 2.38 holds in every cell
  std::vector<double> p = s.pressure;
  int iteration = 0;
  double maxDefect = 0;
  for (;; ++iteration) {
    computeDefect(p, w.defect);
    maxDefect = 0;
    double worst = 0;  // lab frame: max defect / tolerance of its cell (eq. 2.38, relaxed when nearly empty)
    for (int c = 0; c < nc; ++c) {
      if (!cellActive[c]) continue;
      const double rel = std::fabs(w.defect[c]) / (eps[c] * kappa * p[c]);
      maxDefect = std::max(maxDefect, rel);
      if (lab)
        worst = std::max(worst, rel / (eps[c] < kNearlyEmptyVoidFraction
                                           ? std::max(gas.nearlyEmptyTolerance, gas.massDefectTolerance)
                                           : gas.massDefectTolerance));
    }
    const bool converged = lab ? worst < 1 : maxDefect < gas.massDefectTolerance;
    if (iteration > 0 && converged) break;  // one solve at least: implicit in p
    if (iteration >= gas.maxPressureIterations || !std::isfinite(maxDefect))
      throw Instability("gas_pressure", std::isfinite(maxDefect) ? "max mass defect " + std::to_string(maxDefect) : "a non-finite mass defect", state.time,
                        "pressure iteration did not reach eq. 2.38 within " + std::to_string(iteration) + " iterations");
    w.triplets.clear();
    for (int c = 0; c < nc; ++c) w.triplets.emplace_back(c, c, cellActive[c] ? eps[c] * kappa : 1.0);
    for (const GasFlowFace& ff : w.flowFaces) {
      if (ff.inflow) continue;
      const int d = ff.d, f = ff.face;
      const double pl = ff.left < 0 ? s.boundaryPressure[d][f] : p[ff.left];
      const double pr = ff.right < 0 ? s.boundaryPressure[d][f] : p[ff.right];
      const double coef = DT / V * ff.area * w.faceDensity[d][f] * kappa * 0.5 * (pl + pr) * w.b[d][f] * ff.fraction;
      if (ff.left >= 0) w.triplets.emplace_back(ff.left, ff.left, coef);
      if (ff.right >= 0) w.triplets.emplace_back(ff.right, ff.right, coef);
      if (ff.left >= 0 && ff.right >= 0) {
        w.triplets.emplace_back(ff.left, ff.right, -coef);
        w.triplets.emplace_back(ff.right, ff.left, -coef);
      }
    }
    w.matrix.setFromTriplets(w.triplets.begin(), w.triplets.end());
    if (!w.solver.ldlt) {
      w.solver.ldlt = std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>();
      w.solver.ldlt->analyzePattern(w.matrix);
    }
    w.solver.ldlt->factorize(w.matrix);
    w.rhs = -Eigen::Map<const Eigen::VectorXd>(w.defect.data(), nc);
    w.correction = w.solver.ldlt->solve(w.rhs);
    for (int c = 0; c < nc; ++c) p[c] += w.correction[c];
  }

  // 3. conservative update with the accepted fluxes; p from the equation of state
  std::vector<double> massNew = w.massOld;
  for (const GasFlowFace& ff : w.flowFaces) {
    double uf;
    const double flux = faceFlux(ff, p, uf) * DT / V;
    s.velocity[ff.d][ff.face] = uf;
    if (ff.left >= 0) massNew[ff.left] -= flux;
    if (ff.right >= 0) massNew[ff.right] += flux;
  }
  for (int c = 0; c < nc; ++c) {
    if (!cellActive[c]) continue;  // lab frame: a wall cell keeps its last p and rho, holds no gas
    s.density[c] = massNew[c] / eps[c];
    s.pressure[c] = s.density[c] / kappa;
    if (!(s.density[c] > 0))
      throw Instability("gas_density", "cell " + std::to_string(c), state.time, "gas density <= 0 or not finite");
  }
  s.voidFractionOld = eps;
  if (lab) {
    for (int c = 0; c < nc; ++c)
      if (!cellActive[c]) s.voidFractionOld[c] = 0;
    s.wallFractionOld = s.wallFraction;
    setWallGhostVelocities(model, s, ls);
  }
  s.pressureIterations = iteration;
  s.maxMassDefect = maxDefect;
  s.particleForceStale = true;
  ++s.gasSteps;
  w.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  w.cellUpdates += nc;
}

double gasMass(const Model& model, const State& state) {
  if (!model.gas.enabled) return 0;
  double m = 0;
  for (size_t c = 0; c < state.gas.density.size(); ++c) m += state.gas.voidFractionOld[c] * state.gas.density[c];
  return m * model.gas.cellVolume();
}

Vec3 labGasVelocity(const Model& model, const State& state, int cell) {
  const GasGrid g(model.gas);
  const int i = cell % g.n[0], j = (cell / g.n[0]) % g.n[1], k = cell / (g.n[0] * g.n[1]);
  Vec3 u;
  for (int d = 0; d < 3; ++d) {
    std::array<int, 3> lo{i, j, k}, hi{i, j, k};
    hi[d] += 1;
    u[d] = 0.5 * (state.gas.velocity[d][g.face(d, lo)] + state.gas.velocity[d][g.face(d, hi)]);
  }
  if (!model.gas.labFrame()) u.z += boxMotionAt(model.vibration, state.time).v;
  return u;
}

double labFaceVelocityZ(const Model& model, const State& state, int i, int j, int k) {
  const GasGrid g(model.gas);
  const double frame = model.gas.labFrame() ? 0.0 : boxMotionAt(model.vibration, state.time).v;
  return state.gas.velocity[2][g.face(2, i, j, k)] + frame;
}

namespace {
// lab frame: mean pressure of the lowest (highest) layer with gas [Pa]
double layerMeanPressure(const Model& model, const State& state, bool lowest) {
  const GasGrid g(model.gas);
  const std::vector<double>& open = state.gas.wallFraction;
  int k = lowest ? 0 : g.n[2] - 1;
  while (k >= 0 && k < g.n[2] && !layerActive(open[k])) k += lowest ? 1 : -1;
  k = std::clamp(k, 0, g.n[2] - 1);
  double sum = 0;
  for (int j = 0; j < g.n[1]; ++j)
    for (int i = 0; i < g.n[0]; ++i) sum += state.gas.pressure[g.cell(i, j, k)];
  return sum / (g.n[0] * g.n[1]);
}
}  // namespace

double bottomPressure(const Model& model, const State& state) {
  const GasModel& gas = model.gas;
  const GasGrid g(gas);
  const GasState& s = state.gas;
  if (gas.labFrame()) return layerMeanPressure(model, state, true);
  const double gz = model.gravity.z - boxMotionAt(model.vibration, state.time).a;
  double sum = 0;
  for (int j = 0; j < g.n[1]; ++j)
    for (int i = 0; i < g.n[0]; ++i) {
      const int c = g.cell(i, j, 0), f = g.face(2, i, j, 0);
      if (faceKind(gas, 2, 0) == FaceKind::Pressure) {
        sum += 0.5 * (s.pressure[c] + s.boundaryPressure[2][f]);
        continue;
      }
      // half-cell momentum balance below the lowest centre: gas weight and the drag reaction.
      // beta_f holds the half of the cell's particles given to this face, per cell volume V; the
      // half cell has V/2, so its reaction density is 2 (beta u - betaVelocity) [N/m^3]
      const double eps = std::max(s.voidFraction[c], gas.minVoidFraction);
      const double reaction = 2 * (s.beta[2][f] * s.velocity[2][f] - s.betaVelocity[2][f]);
      sum += s.pressure[c] + 0.5 * g.h[2] * (reaction / eps - s.density[c] * gz);
    }
  return sum / (g.n[0] * g.n[1]);
}

double topPressure(const Model& model, const State& state) {
  if (model.gas.labFrame()) return layerMeanPressure(model, state, false);
  const GasGrid g(model.gas);
  double sum = 0;
  for (int j = 0; j < g.n[1]; ++j)
    for (int i = 0; i < g.n[0]; ++i) sum += state.gas.pressure[g.cell(i, j, g.n[2] - 1)];
  return sum / (g.n[0] * g.n[1]);
}

GasStats gasStats(const Model& model, const State& state, const Workspace& work) {
  GasStats st;
  if (!model.gas.enabled) return st;
  const GasGrid g(model.gas);
  st.mass = gasMass(model, state);
  st.relativeMassChange = state.gas.initialMass > 0 ? (st.mass - state.gas.initialMass) / state.gas.initialMass : 0;
  st.pressureIterations = state.gas.pressureIterations;
  st.maxMassDefect = state.gas.maxMassDefect;
  st.bedPressureDrop = bottomPressure(model, state) - topPressure(model, state);
  st.cellsPerSecond = work.gas.seconds > 0 ? work.gas.cellUpdates / work.gas.seconds : 0;
  return st;
}

}  // namespace vibrobed::sim
