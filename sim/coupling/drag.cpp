// Gas-particle momentum exchange, thesis §2.2.3 and appendix A (eqs. 2.11, 2.29, 2.42-2.43).
//
// Design note (momentum conservation with stiff coupling):
//  * weights: a particle's cell weights w_ic (void_fraction.cpp) go to the two faces normal to
//    d of each cell, 1/2 each (eq. 2.43); a face with a fixed velocity (wall, inflow) passes its
//    half to the cell's other face. The particle sees u_i = sum_f W_if u_f and grad p the same way.
//  * once per DT (mapDragToGrid, before solveGas): c_i = 6 pi mu R F(Re, eps) (eq. 2.11) and the
//    backward-Euler factor c'_i = c_i / (1 + DT c_i / m_i), held for the DT. The gas treats
//    beta_f = sum_i W_if c'_i / V implicitly, so a stiff beta (small particles) cannot make the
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

// f(face, W, solved) for the faces normal to d (the design note's W_if)
template <class F>
void forEachFaceWeight(const GasModel& gas, const GasGrid& g, const ParticleWeights& pw, int d, F&& f) {
  forEachCellWeight(g, pw, [&](std::array<int, 3> ijk, double w) {
    auto hi = ijk;
    hi[d] += 1;
    const int fl = g.face(d, ijk), fh = g.face(d, hi);
    const bool sl = faceSolved(faceKind(gas, d, ijk[d])), sh = faceSolved(faceKind(gas, d, hi[d]));
    if (sl && sh) {
      f(fl, 0.5 * w, true);
      f(fh, 0.5 * w, true);
    } else if (sl) {
      f(fl, w, true);
    } else if (sh) {
      f(fh, w, true);
    } else {
      f(fl, 0.5 * w, false);
      f(fh, 0.5 * w, false);
    }
  });
}

Vec3 gasVelocityAt(const GasModel& gas, const GasGrid& g, const GasState& s, const ParticleWeights& pw) {
  Vec3 u;
  for (int d = 0; d < 3; ++d) {
    double sum = 0;
    forEachFaceWeight(gas, g, pw, d, [&](int f, double W, bool) { sum += W * s.velocity[d][f]; });
    u[d] = sum;
  }
  return u;
}

// grad p on the solved faces (ghost pressure behind Pressure faces), zero elsewhere
double faceGradient(const GasModel& gas, const GasGrid& g, const GasState& s, int d, int f) {
  const auto e = g.faceExtent(d);
  std::array<int, 3> ijk{f % e[0], (f / e[0]) % e[1], f / (e[0] * e[1])};
  const FaceKind kind = faceKind(gas, d, ijk[d]);
  if (!faceSolved(kind)) return 0;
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
      forEachFaceWeight(gas, g, pw, d, [&](int f, double W, bool solved) {
        if (!solved) return;
        s.beta[d][f] += W * cHeld / V;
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
      Vec3 gradP;
      for (int d = 0; d < 3; ++d) {
        double sum = 0;
        forEachFaceWeight(gas, g, pw, d, [&](int f, double W, bool) { sum += W * faceGradient(gas, g, s, d, f); });
        gradP[d] = sum;
      }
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
