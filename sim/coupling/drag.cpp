// Gas-particle momentum exchange, thesis §2.2.3 and appendix A (eqs. 2.11, 2.29, 2.42-2.43).
//
// Design note (momentum conservation with stiff coupling):
//  * weights: a particle's cell weights w_ic (void_fraction.cpp) go to the two faces normal to
//    d of each cell, 1/2 each (eq. 2.43): W_if; U_if = W_if eps_f / eps_c (see forEachFaceWeight).
//    The particle sees u_i = sum_f U_if u_f, the gas takes beta_f = sum_i U_if c'_i / V and
//    betaVelocity_f = sum_i W_if c'_i v_i / V, so the two sides match term by term. On a face with
//    a fixed velocity (wall, inflow) that part of the reaction is taken by the wall, as the gas
//    velocity there is prescribed. Away from such faces the exchange is exact (below).
//  * once per DT (mapDragToGrid, before solveGas): c_i = 6 pi mu R F(Re, eps) (eq. 2.11) and the
//    backward-Euler factor c'_i = c_i / (1 + DT c_i / m_i), held for the DT. The gas treats
//    beta_f = sum_i U_if c'_i / V implicitly, so a stiff beta (small particles) cannot make the
//    gas step unstable.
//  * after solveGas (first addDragForces of the next DT): F_i = c'_i (u_i' - v_i) with the new
//    gas velocity and the same v_i and weights, held over the DT's sub-steps. Sum_i F_i DT then
//    equals, to round-off, the drag impulse the gas lost in its step, and a particle's velocity
//    change by drag over one DT is at most (u - v) DT c/m / (1 + DT c/m) < |u - v|: no overshoot
//    however stiff. The price is a one-DT lag and a drag reduced by 1/(1 + DT/tau_p), negligible
//    for the thesis particles (DT/tau_p < 1e-3).
#include "sim/coupling/drag.h"

#include <cmath>

#include "sim/coupling/drag_closures.h"
#include "sim/coupling/void_fraction.h"
#include "sim/gas/flow_solver.h"
#include "sim/gas/grid.h"

namespace vibrobed::sim {

namespace {

struct ParticleWeights {
  AxisWeights axis[3];
};

ParticleWeights weightsAt(const GasGrid& g, const Vec3& x, double R) {
  ParticleWeights pw;
  for (int d = 0; d < 3; ++d) pw.axis[d] = axisWeights(x[d], R, g.h[d], g.n[d]);
  return pw;
}

// f(cell, weight) over the cells a particle covers
template <class F>
void forEachCellWeight(const GasGrid& g, const ParticleWeights& pw, F&& f) {
  const AxisWeights &wx = pw.axis[0], &wy = pw.axis[1], &wz = pw.axis[2];
  for (int c = 0; c < wz.count; ++c)
    for (int b = 0; b < wy.count; ++b)
      for (int a = 0; a < wx.count; ++a)
        f(std::array<int, 3>{wx.first + a, wy.first + b, wz.first + c}, wx.w[a] * wy.w[b] * wz.w[c]);
}

double clampedEps(const GasModel& gas, double eps) { return std::fmax(eps, gas.minVoidFraction); }

// eps on a face as solveGas uses it: mean of the two cells, the interior cell's on the box boundary
double faceVoidFraction(const GasModel& gas, const GasGrid& g, const GasState& s, int d, std::array<int, 3> ijk) {
  const int id = ijk[d];
  auto lo = ijk;
  lo[d] = id - 1;
  if (id == 0) return clampedEps(gas, s.voidFraction[g.cell(ijk)]);
  if (id == g.n[d]) return clampedEps(gas, s.voidFraction[g.cell(lo)]);
  return 0.5 * (clampedEps(gas, s.voidFraction[g.cell(lo)]) + clampedEps(gas, s.voidFraction[g.cell(ijk)]));
}

// the per-cell table of forEachFaceWeight, from the current eps
void buildCellCoupling(const GasModel& gas, const GasGrid& g, const GasState& s, std::vector<GasCellCoupling>& table) {
  table.resize(g.nCells());
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const std::array<int, 3> ijk{i, j, k};
        const int c = g.cell(ijk);
        const double epsCell = clampedEps(gas, s.voidFraction[c]);
        GasCellCoupling& t = table[c];
        for (int d = 0; d < 3; ++d) {
          auto hi = ijk;
          hi[d] += 1;
          t.lo[d] = faceVoidFraction(gas, g, s, d, ijk) / epsCell;
          t.hi[d] = faceVoidFraction(gas, g, s, d, hi) / epsCell;
          t.solvedLo[d] = faceSolved(faceKind(gas, d, ijk[d]));
          t.solvedHi[d] = faceSolved(faceKind(gas, d, hi[d]));
        }
      }
}

// f(face, W, U, solved) for the faces normal to d: half of each cell weight w_ic to each of its
// two faces (eq. 2.43) for the particle velocity part (W), and the same half scaled by
// eps_face / eps_cell for the gas velocity part (U): the particle sees the cell's interstitial
// velocity (mean superficial velocity of the two faces over eps_cell), which stays right in a
// cell next to a jump in eps. `solved` is false for fixed-velocity faces (wall, inflow).
template <class F>
void forEachFaceWeight(const std::vector<GasCellCoupling>& table, const GasGrid& g, const ParticleWeights& pw, int d,
                       F&& f) {
  const auto e = g.faceExtent(d);
  std::array<int, 3> step{1, e[0], e[0] * e[1]};
  forEachCellWeight(g, pw, [&](std::array<int, 3> ijk, double w) {
    const GasCellCoupling& t = table[g.cell(ijk)];
    const int fl = g.face(d, ijk), fh = fl + step[d];
    const double W = 0.5 * w;
    f(fl, W, W * t.lo[d], t.solvedLo[d]);
    f(fh, W, W * t.hi[d], t.solvedHi[d]);
  });
}

Vec3 gasVelocityAt(const std::vector<GasCellCoupling>& table, const GasGrid& g, const GasState& s,
                   const ParticleWeights& pw) {
  Vec3 u;
  for (int d = 0; d < 3; ++d) {
    double sum = 0;
    forEachFaceWeight(table, g, pw, d, [&](int f, double, double U, bool) { sum += U * s.velocity[d][f]; });
    u[d] = sum;
  }
  return u;
}

// dp/dx_d on a solved face (ghost pressure behind Pressure faces)
double faceGradient(const GasGrid& g, const GasState& s, int d, std::array<int, 3> ijk) {
  const int f = g.face(d, ijk);
  double pl, pr;
  if (ijk[d] == 0) {
    pl = s.boundaryPressure[d][f];
  } else {
    auto l = ijk;
    l[d] -= 1;
    pl = s.pressure[g.cell(l)];
  }
  pr = ijk[d] == g.n[d] ? s.boundaryPressure[d][f] : s.pressure[g.cell(ijk)];
  return (pr - pl) / g.h[d];
}

// grad p at a particle: per covered cell the mean of its two face gradients, a fixed face
// taking the value of the cell's other face (buoyancy stays whole next to a wall)
Vec3 pressureGradientAt(const std::vector<GasCellCoupling>& table, const GasGrid& g, const GasState& s,
                        const ParticleWeights& pw) {
  Vec3 grad;
  forEachCellWeight(g, pw, [&](std::array<int, 3> ijk, double w) {
    const GasCellCoupling& t = table[g.cell(ijk)];
    for (int d = 0; d < 3; ++d) {
      auto hi = ijk;
      hi[d] += 1;
      const bool sl = t.solvedLo[d], sh = t.solvedHi[d];
      if (!sl && !sh) continue;
      const double gl = sl ? faceGradient(g, s, d, ijk) : faceGradient(g, s, d, hi);
      const double gh = sh ? faceGradient(g, s, d, hi) : gl;
      grad[d] += w * 0.5 * (gl + gh);
    }
  });
  return grad;
}

}  // namespace

void mapDragToGrid(const Model& model, State& state, Workspace& work) {
  const int nThreads = work.nThreads;
  const GasModel& gas = model.gas;
  const GasGrid g(gas);
  GasState& s = state.gas;
  const int n = state.nParticles;
  const double V = g.volume(), mu = gas.viscosity;
  std::vector<GasCellCoupling>& table = work.gas.cellCoupling;
  buildCellCoupling(gas, g, s, table);
  s.dragCoefficient.resize(n);
  s.couplingPosition.resize(n);
  s.couplingVelocity.resize(n);
  // per particle, in parallel: c'_i from the local eps, rho and slip velocity
#pragma omp parallel for schedule(static) num_threads(nThreads)
  for (int p = 0; p < n; ++p) {
    const double R = state.radius[p];
    const Vec3 v = state.velocity[p];
    const ParticleWeights pw = weightsAt(g, state.position[p], R);
    double eps = 0, rho = 0;
    forEachCellWeight(g, pw, [&](std::array<int, 3> ijk, double w) {
      eps += w * s.voidFraction[g.cell(ijk)];
      rho += w * s.density[g.cell(ijk)];
    });
    eps = std::fmax(eps, gas.minVoidFraction);
    const Vec3 u = gasVelocityAt(table, g, s, pw);
    const double Re = 2 * R * rho * eps * norm(u - v) / mu;
    const double c = 6 * M_PI * mu * R * dragFactor(gas.closure, Re, eps);  // eq. 2.11
    s.dragCoefficient[p] = c / (1 + gas.timeStep * c * state.invMass[p]);
    s.couplingPosition[p] = state.position[p];
    s.couplingVelocity[p] = v;
  }
  // onto the faces, serially (the sums are then independent of the thread count)
  for (int d = 0; d < 3; ++d) {
    s.beta[d].assign(g.nFaces(d), 0.0);
    s.betaVelocity[d].assign(g.nFaces(d), 0.0);
  }
  for (int p = 0; p < n; ++p) {
    const ParticleWeights pw = weightsAt(g, s.couplingPosition[p], state.radius[p]);
    const double cHeld = s.dragCoefficient[p];
    const Vec3& v = s.couplingVelocity[p];
    for (int d = 0; d < 3; ++d) {
      forEachFaceWeight(table, g, pw, d, [&](int f, double W, double U, bool solved) {
        if (!solved) return;
        s.beta[d][f] += U * cHeld / V;
        s.betaVelocity[d][f] += W * cHeld * v[d] / V;
      });
    }
  }
  s.particleForceStale = true;
}

void addDragForces(const Model& model, State& state, Workspace& work) {
  const GasModel& gas = model.gas;
  GasState& s = state.gas;
  const int n = state.nParticles;
  if (s.particleForceStale || static_cast<int>(s.particleForce.size()) != n) {
    const GasGrid g(gas);
    std::vector<GasCellCoupling>& table = work.gas.cellCoupling;
    buildCellCoupling(gas, g, s, table);
    s.particleForce.assign(n, Vec3{});
    s.particleDrag.assign(n, Vec3{});
    const int mapped = std::min<int>(n, s.dragCoefficient.size());
#pragma omp parallel for schedule(static) num_threads(work.nThreads)
    for (int p = 0; p < mapped; ++p) {
      const double R = state.radius[p];
      const ParticleWeights pw = weightsAt(g, s.couplingPosition[p], R);
      const Vec3 u = gasVelocityAt(table, g, s, pw);
      const Vec3 gradP = pressureGradientAt(table, g, s, pw);
      const Vec3 drag = s.dragCoefficient[p] * (u - s.couplingVelocity[p]);  // eq. 2.11, held over DT
      s.particleDrag[p] = drag;
      s.particleForce[p] = drag - (4.0 / 3.0 * M_PI * R * R * R) * gradP;
    }
    s.particleForceStale = false;
  }
  for (int p = 0; p < n; ++p)
    if (state.invMass[p] > 0) state.force[p] += s.particleForce[p];
}

void initGasState(const Model& model, State& state) {
  if (!model.gas.enabled) return;
  allocateGasState(model, state.gas);
  Workspace scratch;
  computeVoidFraction(model, state, scratch);
  setHydrostaticGas(model, state);
  mapDragToGrid(model, state, scratch);
}

}  // namespace vibrobed::sim
