// Gas-particle momentum exchange, thesis §2.2.3 and appendix A (eqs. 2.11, 2.29, 2.42-2.43).
//
// Design note (momentum conservation with stiff coupling):
//  * weights: a particle's cell weights w_ic (void_fraction.cpp) go to the two faces normal to
//    d of each cell, 1/2 each (eq. 2.43): W_if; U_if = W_if eps_f / eps_c, so that the particle
//    sees its cells' interstitial velocity (buildCellCoupling). Fixed-velocity faces get their
//    beta too: solveGas ignores it, gasStats turns it into the wall pressure (bed pressure drop).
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
//  * lab-frame gas (GasModel::frame): the particles stay in the frame of the bottom plate
//    (sim/particle_frame.h: the box frame with m (g - a_box) when the bottom vibrates, the lab
//    frame when it is fixed), whose dynamics are those of the lab frame with the plates moving as
//    bodies of infinite mass (eq. 2.10 with the wall velocity: contacts depend on relative
//    positions and velocities only); the exchange takes their lab positions and velocities
//    (toLabFrame: + the frame's lab offset and velocity), and F_d = c' (u - v) is the same in both.
#include "sim/coupling/drag.h"

#include <algorithm>
#include <cmath>

#include "sim/coupling/drag_closures.h"
#include "sim/coupling/void_fraction.h"
#include "sim/gas/flow_solver.h"
#include "sim/gas/grid.h"
#include "sim/gas/moving_walls.h"
#include "sim/particle_frame.h"
#include "sim/vibration.h"

namespace vibrobed::sim {

namespace {

double clampedEps(const GasModel& gas, double eps) { return std::fmax(eps, gas.minVoidFraction); }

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

// the per-cell table from the current gas fields: eps, rho; the interstitial velocity
// sum_d 1/2 (eps_lo u_lo + eps_hi u_hi) / eps_cell, which stays right next to a jump in eps;
// grad p as the mean of the two face gradients, a fixed face taking the gradient of its
// momentum balance at rest (buoyancy stays whole next to a wall)
void buildCellCoupling(const Model& model, const State& state, const GasGrid& g, const Vec3& body,
                       std::vector<GasCellCoupling>& table) {
  const GasModel& gas = model.gas;
  const GasState& s = state.gas;
  table.resize(g.nCells());
  // lab frame: the drag sees eps_em (eq. 2.31); a cut cell gives its drag to its z faces by the
  // shares of its gas region, and a z face under or over a plate is not solved
  const bool lab = gas.labFrame();
  const PlatePositions plates = platePositionsAt(model, state.time);
  const int nz = g.n[2];
  auto layerHasGas = [&](int k) { return !lab || (k >= 0 && k < nz && layerActive(s.wallFraction[k])); };
  auto cellEps = [&](int c) {
    if (!lab) return clampedEps(gas, s.voidFraction[c]);
    const double open = s.wallFraction[c / (g.n[0] * g.n[1])];
    return clampedEps(gas, layerActive(open) ? std::min(s.voidFraction[c] / open, 1.0) : 1.0);  // eq. 2.33
  };
  auto zSolved = [&](int k) {
    if (!lab) return faceSolved(faceKind(gas, 2, k));
    const bool below = layerHasGas(k - 1), above = layerHasGas(k);
    if (below && above) return true;
    if (above && k == 0) return gas.boundary[kBottom].type == GasBoundary::Pressure;
    if (below && k == nz) return gas.boundary[kTop].type == GasBoundary::Pressure;
    return false;
  };
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const std::array<int, 3> ijk{i, j, k};
        const int c = g.cell(ijk);
        GasCellCoupling& t = table[c];
        t.eps = cellEps(c);
        t.rho = s.density[c];
        for (int d = 0; d < 3; ++d) {
          auto lo = ijk, hi = ijk;
          lo[d] -= 1;
          hi[d] += 1;
          const bool lowEdge = ijk[d] == 0 || (d == 2 && !layerHasGas(k - 1));
          const bool highEdge = ijk[d] == g.n[d] - 1 || (d == 2 && !layerHasGas(k + 1));
          const double epsLo = lowEdge ? t.eps : 0.5 * (t.eps + cellEps(g.cell(lo)));
          const double epsHi = highEdge ? t.eps : 0.5 * (t.eps + cellEps(g.cell(hi)));
          t.faceLo[d] = g.face(d, ijk);
          const int faceHi = g.face(d, hi);
          t.lo[d] = epsLo / t.eps;
          t.hi[d] = epsHi / t.eps;
          t.solvedLo[d] = d == 2 ? zSolved(k) : faceSolved(faceKind(gas, d, ijk[d]));
          t.solvedHi[d] = d == 2 ? zSolved(k + 1) : faceSolved(faceKind(gas, d, hi[d]));
          if (lab && d == 2) {
            double sLo, sHi;
            layerShares(gas, plates, k, sLo, sHi);
            t.twiceShareLo[d] = 2 * sLo;
            t.twiceShareHi[d] = 2 * sHi;
            // on the side of a plate the gas moves with the plate (plus the inflow through it),
            // not with the extrapolated ghost of eq. 2.37, which is for the solver's stencils
            auto faceVelocity = [&](int f, bool solved, bool low) {
              if (solved) return s.velocity[d][f];
              if (low) {
                const double inflow = gas.boundary[kBottom].type == GasBoundary::Inflow ? gas.boundary[kBottom].inflowVelocity : 0.0;
                return plates.vBottom + inflow / t.eps;
              }
              return plates.vTop;
            };
            t.velocity[d] = sLo * t.lo[d] * faceVelocity(t.faceLo[d], t.solvedLo[d], true) +
                            sHi * t.hi[d] * faceVelocity(faceHi, t.solvedHi[d], false);
          } else {
            t.velocity[d] = 0.5 * (t.lo[d] * s.velocity[d][t.faceLo[d]] + t.hi[d] * s.velocity[d][faceHi]);
          }
          // on a fixed-velocity face: the gradient the momentum balance at rest of the half cell
          // between the face and the cell centre implies (gas weight and drag reaction). beta_f is
          // per cell volume V, the half cell has V/2, so the reaction density there is twice it:
          // dp/dx = -2 (beta u - betaVelocity) / eps + rho (g - a). This makes the mixture balance
          // exact next to a distributor or wall (see bottomPressure).
          auto fixedGradient = [&](int f) {
            return -2 * (s.beta[d][f] * s.velocity[d][f] - s.betaVelocity[d][f]) / t.eps + t.rho * body[d];
          };
          double grad = 0;
          if (lab && d == 2 && t.solvedLo[d] != t.solvedHi[d]) {
            // a cell cut by a lab-frame plate: the solved face's gradient over the part of its gas
            // region on that side of the centre; between the plate and the centre the momentum
            // balance of that gas, which moves with the plate: its drag reaction (the plate face's
            // beta, per the volume span A of that part) and rho (g - a_plate), as fixedGradient
            const bool below = !t.solvedLo[d];  // the plate is under the cell
            const int f = below ? t.faceLo[d] : faceHi;
            const double h = g.h[2], centre = (k + 0.5) * h;
            const double span = below ? centre - plates.bottom : plates.top - centre;
            const double aPlate = (below ? gas.bottomMoves : gas.topMoves) ? boxMotionAt(model.vibration, state.time).a : 0.0;
            const double solved = below ? faceGradient(g, s, d, hi) : faceGradient(g, s, d, ijk);
            double sLo, sHi;
            layerShares(gas, plates, k, sLo, sHi);
            const double sPlate = below ? sLo : sHi;
            const double atPlate =
                span > 0 ? -(s.beta[d][f] * s.velocity[d][f] - s.betaVelocity[d][f]) * h / (span * t.eps) +
                               t.rho * (model.gravity.z - aPlate)
                         : 0.0;
            grad = sPlate * atPlate + (1 - sPlate) * solved;
          } else if (!(d == 1 && gas.twoDimensional())) {
            const double gl = t.solvedLo[d] ? faceGradient(g, s, d, ijk) : fixedGradient(t.faceLo[d]);
            const double gh = t.solvedHi[d] ? faceGradient(g, s, d, hi) : fixedGradient(faceHi);
            grad = 0.5 * (gl + gh);
          }
          t.pressureGradient[d] = grad;
        }
      }
}

// g - a_box at the current time in the box frame, g in the lab frame
Vec3 bodyAcceleration(const Model& model, const State& state) {
  if (model.gas.labFrame()) return model.gravity;
  return model.gravity - Vec3{0, 0, boxMotionAt(model.vibration, state.time).a};
}

// the CSR weights belong to GasState::couplingPosition; rebuilt when another workspace made them
// (particles added after the last mapping have no coupling until the next one)
void ensureParticleWeights(const Model& model, const State& state, Workspace& work) {
  const int mapped = std::min<int>(state.nParticles, state.gas.couplingPosition.size());
  const GasParticleWeights& pw = work.gas.particleWeights;
  if (static_cast<int>(pw.start.size()) >= mapped + 1) return;
  computeParticleWeights(model, state.gas.couplingPosition, state.radius, state.species, mapped, work.gas.particleWeights);
}

}  // namespace

void toLabFrame(const Model& model, double t, std::vector<Vec3>& position, std::vector<Vec3>& velocity) {
  const BoxMotion frame = particleFrameAt(model, t);  // eqs. 2.22-2.23, or at rest at A
  for (Vec3& x : position) x.z += frame.z;
  for (Vec3& v : velocity) v.z += frame.v;
}

void mapDragToGrid(const Model& model, State& state, Workspace& work) {
  const GasModel& gas = model.gas;
  const GasGrid g(gas);
  GasState& s = state.gas;
  const int n = state.nParticles;
  const double V = g.volume(), mu = gas.viscosity;
  std::vector<GasCellCoupling>& table = work.gas.cellCoupling;
  buildCellCoupling(model, state, g, bodyAcceleration(model, state), table);
  s.couplingPosition = state.position;
  s.couplingVelocity = state.velocity;
  if (gas.labFrame()) toLabFrame(model, state.time, s.couplingPosition, s.couplingVelocity);
  s.dragCoefficient.resize(n);
  ensureParticleWeights(model, state, work);
  const GasParticleWeights& pw = work.gas.particleWeights;
  // per particle, in parallel: c'_i from the local eps, rho and slip velocity
#pragma omp parallel for schedule(static) num_threads(work.nThreads)
  for (int p = 0; p < n; ++p) {
    double eps = 0, rho = 0;
    Vec3 u;
    for (int e = pw.start[p]; e < pw.start[p + 1]; ++e) {
      const GasCellCoupling& t = table[pw.cell[e]];
      eps += pw.weight[e] * t.eps;
      rho += pw.weight[e] * t.rho;
      u += pw.weight[e] * t.velocity;
    }
    if (pw.start[p] == pw.start[p + 1]) {  // the intruder: not coupled
      s.dragCoefficient[p] = 0;
      continue;
    }
    const double R = state.radius[p];
    const double Re = 2 * R * rho * eps * norm(u - s.couplingVelocity[p]) / mu;
    const double c = 6 * M_PI * mu * R * dragFactor(gas.closure, Re, eps);  // eq. 2.11
    s.dragCoefficient[p] = c / (1 + gas.timeStep * c * state.invMass[p]);
  }
  // onto the faces, serially (the sums are then independent of the thread count)
  for (int d = 0; d < 3; ++d) {
    s.beta[d].assign(g.nFaces(d), 0.0);
    s.betaVelocity[d].assign(g.nFaces(d), 0.0);
  }
  std::array<int, 3> stride;
  for (int d = 0; d < 3; ++d) {
    const auto ext = g.faceExtent(d);
    stride[d] = d == 0 ? 1 : d == 1 ? ext[0] : ext[0] * ext[1];
  }
  for (int p = 0; p < n; ++p) {
    const double cHeld = s.dragCoefficient[p] / V;
    const Vec3& v = s.couplingVelocity[p];
    for (int e = pw.start[p]; e < pw.start[p + 1]; ++e) {
      const GasCellCoupling& t = table[pw.cell[e]];
      const double W = 0.5 * pw.weight[e] * cHeld;
      for (int d = 0; d < 3; ++d) {
        const double wLo = W * t.twiceShareLo[d], wHi = W * t.twiceShareHi[d];  // == W unless cut
        s.beta[d][t.faceLo[d]] += wLo * t.lo[d];
        s.betaVelocity[d][t.faceLo[d]] += wLo * v[d];
        s.beta[d][t.faceLo[d] + stride[d]] += wHi * t.hi[d];
        s.betaVelocity[d][t.faceLo[d] + stride[d]] += wHi * v[d];
      }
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
    buildCellCoupling(model, state, g, bodyAcceleration(model, state), table);
    ensureParticleWeights(model, state, work);
    const GasParticleWeights& pw = work.gas.particleWeights;
    s.particleForce.assign(n, Vec3{});
    s.particleDrag.assign(n, Vec3{});
    const int mapped = std::min<int>(n, s.dragCoefficient.size());
#pragma omp parallel for schedule(static) num_threads(work.nThreads)
    for (int p = 0; p < mapped; ++p) {
      Vec3 u, gradP;
      for (int e = pw.start[p]; e < pw.start[p + 1]; ++e) {
        const GasCellCoupling& t = table[pw.cell[e]];
        u += pw.weight[e] * t.velocity;
        gradP += pw.weight[e] * t.pressureGradient;
      }
      const double R = state.radius[p];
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
