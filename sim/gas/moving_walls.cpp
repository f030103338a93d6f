// Plate positions and wall volumes of the lab-frame gas grid, thesis §2.3.2 (eqs. 2.30-2.33).
#include "sim/gas/moving_walls.h"

#include <algorithm>
#include <array>
#include <string>

#include "sim/errors.h"
#include "sim/gas/grid.h"
#include "sim/vibration.h"

namespace vibrobed::sim {

PlatePositions platePositionsAt(const Model& model, double t) {
  const GasModel& gas = model.gas;
  PlatePositions p;
  const double top = gas.cells[2] * gas.cellSize[2];
  if (!gas.labFrame()) {
    p.top = top;
    return p;
  }
  // lab z: a moving wall follows z_box(t) (eq. 2.22), a fixed one stays at the mean position A
  const BoxMotion box = boxMotionAt(model.vibration, t);
  const double A = model.vibration.amplitude;
  if (gas.boundary[kBottom].type == GasBoundary::Pressure) {
    p.bottom = 0;
  } else {
    p.bottom = (gas.bottomMoves ? box.z : A) - gas.gridBottom;
    p.vBottom = gas.bottomMoves ? box.v : 0;
  }
  if (gas.boundary[kTop].type == GasBoundary::Pressure) {
    p.top = top;
  } else {
    p.top = (gas.topMoves ? box.z : A) + model.box.size.z - gas.gridBottom;
    p.vTop = gas.topMoves ? box.v : 0;
  }
  return p;
}

double layerOpenFraction(const GasModel& gas, const PlatePositions& p, int k) {
  const double h = gas.cellSize[2];
  if (k * h >= p.bottom && (k + 1) * h <= p.top) return 1.0;  // uncut: exactly 1, not 1 - round-off
  const double lo = std::max(k * h, p.bottom), hi = std::min((k + 1) * h, p.top);
  return std::clamp((hi - lo) / h, 0.0, 1.0);
}

double staggeredOpenFraction(const GasModel& gas, const PlatePositions& p, int k) {
  const double h = gas.cellSize[2];
  if ((k - 0.5) * h >= p.bottom && (k + 0.5) * h <= p.top) return 1.0;
  const double lo = std::max((k - 0.5) * h, p.bottom), hi = std::min((k + 0.5) * h, p.top);
  return std::clamp((hi - lo) / h, 0.0, 1.0);
}

void layerShares(const GasModel& gas, const PlatePositions& p, int k, double& lo, double& hi) {
  const double h = gas.cellSize[2];
  const double a = std::max(k * h, p.bottom), b = std::min((k + 1) * h, p.top), centre = (k + 0.5) * h;
  if (!(b > a) || (k * h >= p.bottom && (k + 1) * h <= p.top)) {  // uncut (or no gas): half each, exactly
    lo = hi = 0.5;
    return;
  }
  lo = std::clamp((std::min(centre, b) - a) / (b - a), 0.0, 1.0);
  hi = 1 - lo;
}

void wallFractionsAt(const Model& model, double t, std::vector<double>& out) {
  const GasModel& gas = model.gas;
  out.assign(gas.cells[2], 1.0);
  if (!gas.labFrame()) return;
  const PlatePositions p = platePositionsAt(model, t);
  for (int k = 0; k < gas.cells[2]; ++k) out[k] = layerOpenFraction(gas, p, k);
}

void updateWallFractions(const Model& model, State& state) {
  GasState& s = state.gas;
  const GasModel& gas = model.gas;
  std::vector<double> open;
  wallFractionsAt(model, state.time, open);
  if (s.wallFraction.size() != open.size()) s.wallFraction.assign(open.size(), 1.0);
  const int layer = gas.cells[0] * gas.cells[1];
  for (int k = 0; k < gas.cells[2]; ++k) {
    if (open[k] == s.wallFraction[k]) continue;
    for (int c = k * layer; c < (k + 1) * layer; ++c) {
      // eq. 2.33; a layer the wall uncovers holds no particles yet: eps_em = 1
      const double em = layerActive(s.wallFraction[k]) ? std::clamp(s.voidFraction[c] / s.wallFraction[k], 0.0, 1.0) : 1.0;
      s.voidFraction[c] = open[k] * em;  // eq. 2.30
    }
    s.wallFraction[k] = open[k];
  }
}

}  // namespace vibrobed::sim

namespace vibrobed::sim {

void beginLabStep(const Model& model, State& state, double DT, std::vector<double>& massOld, LabStep& ls) {
  const GasModel& gas = model.gas;
  GasState& s = state.gas;
  const GasGrid g(gas);
  const int nz = g.n[2], layer = g.n[0] * g.n[1], nc = g.nCells();
  const double kappa = gas.densityPerPressure(), h = g.h[2];
  ls.before = platePositionsAt(model, state.time - DT);
  ls.now = platePositionsAt(model, state.time);
  ls.openOld = s.wallFractionOld;
  updateWallFractions(model, state);  // eq. 2.30 at t
  ls.open = s.wallFraction;
  ls.active.assign(nz, 0);
  ls.activeOld.assign(nz, 0);
  ls.first = nz;
  ls.last = -1;
  for (int k = 0; k < nz; ++k) {
    ls.active[k] = layerActive(ls.open[k]);
    ls.activeOld[k] = layerActive(ls.openOld[k]);
    if (ls.active[k]) ls.first = std::min(ls.first, k), ls.last = std::max(ls.last, k);
  }
  if (ls.last < 0) throw Instability("gas_walls", "no gas layer left", state.time, "the plates closed the gas region");
  massOld.resize(nc);
  for (int c = 0; c < nc; ++c) massOld[c] = s.voidFractionOld[c] * s.density[c];

  // removal: mass and x/y momentum to the nearest active layer in the direction of vibration
  ls.removed = ls.added = 0;
  for (int k = 0; k < nz; ++k) {
    if (!ls.activeOld[k] || ls.active[k]) continue;
    const int kt = k < ls.first ? ls.first : ls.last;
    ++ls.removed;
    for (int d = 0; d < 2; ++d) {
      if (d == 1 && gas.twoDimensional()) continue;
      const auto e = g.faceExtent(d);
      for (int j = 0; j < e[1]; ++j)
        for (int i = 0; i < e[0]; ++i) {
          // face mass: mean of the (eps rho) of the cells on its two sides in the layer
          auto faceMass = [&](int kk) {
            std::array<int, 3> lo{i, j, kk}, hi{i, j, kk};
            lo[d] -= 1;
            double m = 0;
            int n = 0;
            if (lo[d] >= 0) m += massOld[g.cell(lo)], ++n;
            if (hi[d] < g.n[d]) m += massOld[g.cell(hi)], ++n;
            return n ? m / n : 0.0;
          };
          const double mk = faceMass(k), mt = faceMass(kt);
          double& ut = s.velocity[d][g.face(d, i, j, kt)];
          const double uk = s.velocity[d][g.face(d, i, j, k)];
          if (mk + mt > 0) ut = (mt * ut + mk * uk) / (mt + mk);
        }
    }
    for (int c = k * layer; c < (k + 1) * layer; ++c) {
      massOld[c - k * layer + kt * layer] += massOld[c];
      massOld[c] = 0;
    }
  }

  // roles of the z faces and the staggered open fractions at t
  ls.zRole.assign(nz + 1, ZFaceRole::Closed);
  ls.zFraction.assign(nz + 1, 1.0);
  ls.stagOpen.assign(nz + 1, 1.0);
  for (int k = 0; k <= nz; ++k) {
    const bool below = k > 0 && ls.active[k - 1], above = k < nz && ls.active[k];
    if (below && above) ls.zRole[k] = ZFaceRole::Solved;
    else if (above && k == 0 && gas.boundary[kBottom].type == GasBoundary::Pressure) ls.zRole[k] = ZFaceRole::Solved;
    else if (below && k == nz && gas.boundary[kTop].type == GasBoundary::Pressure) ls.zRole[k] = ZFaceRole::Solved;
    else if (above && k == ls.first && gas.boundary[kBottom].type == GasBoundary::Inflow) ls.zRole[k] = ZFaceRole::Inflow;
    if (k > 0 && k < nz) ls.stagOpen[k] = staggeredOpenFraction(gas, ls.now, k);
  }

  // addition: eq. 2.34 for the pressure, the neighbour's velocities, flux fraction of fig. 2.6
  for (int k = 0; k < nz; ++k) {
    if (ls.activeOld[k] || !ls.active[k]) continue;
    ++ls.added;
    const bool fromBelow = k == ls.first && k + 1 < nz && ls.activeOld[k + 1];  // the bottom plate moved down
    const int kn = fromBelow ? k + 1 : k - 1;
    if (kn < 0 || kn >= nz || !ls.activeOld[kn])
      throw Instability("gas_walls", "layer " + std::to_string(k), state.time,
                        "a plate crossed more than one cell layer in a gas step");
    const int kf = fromBelow ? k + 1 : k;  // the face between the new layer and its neighbour
    if (fromBelow) {
      const double span = ls.before.bottom - ls.now.bottom;
      ls.zFraction[kf] = span > 0 ? std::clamp((kf * h - ls.now.bottom) / span, 0.0, 1.0) : 1.0;
    } else {
      const double span = ls.now.top - ls.before.top;
      ls.zFraction[kf] = span > 0 ? std::clamp((ls.now.top - kf * h) / span, 0.0, 1.0) : 1.0;
    }
    const int kg = fromBelow ? kn + 1 : kn - 1;  // the neighbour's other side, for dp/dz
    const bool haveGradient = kg >= 0 && kg < nz && ls.activeOld[kg];
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const int c = g.cell(i, j, k), cn = g.cell(i, j, kn);
        const double dpdz = haveGradient ? (s.pressure[g.cell(i, j, kg)] - s.pressure[cn]) / ((kg - kn) * h) : 0.0;
        s.pressure[c] = s.pressure[cn] + (k - kn) * h * dpdz;  // eq. 2.34
        s.density[c] = kappa * s.pressure[c];
      }
    for (int d = 0; d < 2; ++d) {
      if (d == 1 && gas.twoDimensional()) continue;
      const auto e = g.faceExtent(d);
      for (int j = 0; j < e[1]; ++j)
        for (int i = 0; i < e[0]; ++i) s.velocity[d][g.face(d, i, j, k)] = s.velocity[d][g.face(d, i, j, kn)];
    }
  }
  setWallGhostVelocities(model, s, ls);
}

void setWallGhostVelocities(const Model& model, GasState& s, const LabStep& ls) {
  const GasGrid g(model.gas);
  const int nz = g.n[2];
  std::vector<double>& u = s.velocity[2];
  auto solved = [&](int k) { return k >= 0 && k <= nz && ls.zRole[k] == ZFaceRole::Solved; };
  for (int j = 0; j < g.n[1]; ++j)
    for (int i = 0; i < g.n[0]; ++i) {
      auto at = [&](int k) -> double& { return u[g.face(2, i, j, k)]; };
      // bottom: face `first` under the lowest gas layer, eq. 2.37
      if (!solved(ls.first)) {
        const int k = ls.first;
        at(k) = solved(k + 1) && solved(k + 2) ? 2 * at(k + 1) - at(k + 2) : solved(k + 1) ? at(k + 1) : ls.now.vBottom;
        for (int kk = 0; kk < k; ++kk) at(kk) = ls.now.vBottom;
      }
      // top: face `last + 1` over the highest gas layer
      if (!solved(ls.last + 1)) {
        const int k = ls.last + 1;
        at(k) = solved(k - 1) && solved(k - 2) ? 2 * at(k - 1) - at(k - 2) : solved(k - 1) ? at(k - 1) : ls.now.vTop;
        for (int kk = k + 1; kk <= nz; ++kk) at(kk) = ls.now.vTop;
      }
    }
}

}  // namespace vibrobed::sim
