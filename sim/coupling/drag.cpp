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

// f(face, W, U, solved) for the faces normal to d: half of each cell weight w_ic to each of its
// two faces (eq. 2.43) for the particle velocity part (W), and the same half scaled by
// eps_face / eps_cell for the gas velocity part (U): the particle sees the cell's interstitial
// velocity (mean superficial velocity of the two faces over eps_cell), which stays right in a
// cell next to a jump in eps. `solved` is false for fixed-velocity faces (wall, inflow).
template <class F>
void forEachFaceWeight(const GasModel& gas, const GasGrid& g, const GasState& s, const ParticleWeights& pw, int d,
                       F&& f) {
  forEachCellWeight(g, pw, [&](std::array<int, 3> ijk, double w) {
    auto hi = ijk;
    hi[d] += 1;
    const double epsCell = clampedEps(gas, s.voidFraction[g.cell(ijk)]);
    const double Wl = 0.5 * w, Wh = 0.5 * w;
    f(g.face(d, ijk), Wl, Wl * faceVoidFraction(gas, g, s, d, ijk) / epsCell, faceSolved(faceKind(gas, d, ijk[d])));
    f(g.face(d, hi), Wh, Wh * faceVoidFraction(gas, g, s, d, hi) / epsCell, faceSolved(faceKind(gas, d, hi[d])));
  });
}

Vec3 gasVelocityAt(const GasModel& gas, const GasGrid& g, const GasState& s, const ParticleWeights& pw) {
  Vec3 u;
  for (int d = 0; d < 3; ++d) {
    double sum = 0;
    forEachFaceWeight(gas, g, s, pw, d, [&](int f, double, double U, bool) { sum += U * s.velocity[d][f]; });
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
Vec3 pressureGradientAt(const GasModel& gas, const GasGrid& g, const GasState& s, const ParticleWeights& pw) {
  Vec3 grad;
  forEachCellWeight(g, pw, [&](std::array<int, 3> ijk, double w) {
    for (int d = 0; d < 3; ++d) {
      auto hi = ijk;
      hi[d] += 1;
      const bool sl = faceSolved(faceKind(gas, d, ijk[d])), sh = faceSolved(faceKind(gas, d, hi[d]));
      if (!sl && !sh) continue;
      const double gl = sl ? faceGradient(g, s, d, ijk) : faceGradient(g, s, d, hi);
      const double gh = sh ? faceGradient(g, s, d, hi) : gl;
      grad[d] += w * 0.5 * (gl + gh);
    }
  });
  return grad;
}

}  // namespace

void mapDragToGrid(const Model& model, State& state) {
  const GasModel& gas = model.gas;
  const GasGrid g(gas);
  GasState& s = state.gas;
  const int n = state.nParticles;
  const double V = g.volume(), mu = gas.viscosity;
  for (int d = 0; d < 3; ++d) {
    s.beta[d].assign(g.nFaces(d), 0.0);
    s.betaVelocity[d].assign(g.nFaces(d), 0.0);
  }
  s.dragCoefficient.resize(n);
  s.couplingPosition.resize(n);
  s.couplingVelocity.resize(n);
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
    const Vec3 u = gasVelocityAt(gas, g, s, pw);
    const double Re = 2 * R * rho * eps * norm(u - v) / mu;
    const double c = 6 * M_PI * mu * R * dragFactor(gas.closure, Re, eps);  // eq. 2.11
    const double cHeld = c / (1 + gas.timeStep * c * state.invMass[p]);
    s.dragCoefficient[p] = cHeld;
    s.couplingPosition[p] = state.position[p];
    s.couplingVelocity[p] = v;
    for (int d = 0; d < 3; ++d) {
      forEachFaceWeight(gas, g, s, pw, d, [&](int f, double W, double U, bool solved) {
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
    s.particleForce.assign(n, Vec3{});
    s.particleDrag.assign(n, Vec3{});
    const int mapped = std::min<int>(n, s.dragCoefficient.size());
    for (int p = 0; p < mapped; ++p) {
      const double R = state.radius[p];
      const ParticleWeights pw = weightsAt(g, s.couplingPosition[p], R);
      const Vec3 u = gasVelocityAt(gas, g, s, pw);
      const Vec3 gradP = pressureGradientAt(gas, g, s, pw);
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
  mapDragToGrid(model, state);
}

}  // namespace vibrobed::sim
