// The intruder of thesis ch. 6: a separate partner list through the cell grid (the grid's cell size
// comes from the small particles), its contacts and wall contacts, hold / release / guide walls.
#include "sim/dem/intruder.h"

#include <algorithm>
#include <cmath>

#include "sim/dem/contact_law.h"

namespace vibrobed::sim {

int findIntruder(const Model& model, const State& state) {
  if (!model.intruder.enabled) return -1;
  for (int i = 0; i < state.nParticles; ++i)
    if (state.species[i] == model.intruder.species) return i;
  return -1;
}

namespace {

bool guideFace(const Model& model, const Plane& p) {
  return model.intruder.guided && std::fabs(p.normal.y) > 0.999;  // the front / back faces
}

void buildIntruderList(const Model& model, const State& state, Workspace& work) {
  IntruderList& il = work.intruder;
  const CellGrid& g = work.cells;
  const int I = il.index;
  const Vec3 p = state.position[I];
  const double R = state.radius[I];
  il.reach = model.neighborSkin + model.intruder.moveSkin;
  // cells hold the positions of the last pair-list build; particles moved <= skin/2 since
  const double rSmall = 0.5 * (g.cellSize - model.neighborSkin);
  const double ext = R + rSmall + il.reach + 0.5 * model.neighborSkin;
  const double inv = 1.0 / g.cellSize;
  auto range = [&](double c, double o, int n, int& lo, int& hi) {
    lo = std::clamp(static_cast<int>(std::floor((c - ext - o) * inv)), 0, n - 1);
    hi = std::clamp(static_cast<int>(std::floor((c + ext - o) * inv)), 0, n - 1);
  };
  int x0, x1, y0, y1, z0, z1;
  range(p.x, g.origin.x, g.nx, x0, x1);
  range(p.y, g.origin.y, g.ny, y0, y1);
  range(p.z, g.origin.z, g.nz, z0, z1);
  // the old springs, matched by partner after the rebuild (both sides ascending)
  std::vector<std::int32_t> oldPartner;
  std::vector<Vec3> oldHistory;
  oldPartner.swap(il.partner);
  oldHistory.swap(il.history);
  for (int z = z0; z <= z1; ++z)
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const int cell = (z * g.ny + y) * g.nx + x;
        for (int k = g.cellStart[cell]; k < g.cellStart[cell + 1]; ++k) {
          const int j = g.items[k];
          if (j == I) continue;
          const double cut = R + state.radius[j] + il.reach;
          if (norm2(state.position[j] - p) < cut * cut) il.partner.push_back(j);
        }
      }
  std::sort(il.partner.begin(), il.partner.end());
  if (model.tangentialHistory) {
    il.history.assign(il.partner.size(), Vec3{});
    size_t o = 0;
    for (size_t k = 0; k < il.partner.size() && o < oldPartner.size(); ++k) {
      while (o < oldPartner.size() && oldPartner[o] < il.partner[k]) ++o;
      if (o < oldPartner.size() && oldPartner[o] == il.partner[k] && o < oldHistory.size()) il.history[k] = oldHistory[o];
    }
  }
  il.positionAtBuild = p;
  il.valid = true;
  ++il.builds;
}

}  // namespace

void updateIntruderList(const Model& model, const State& state, Workspace& work, bool pairsRebuilt) {
  IntruderList& il = work.intruder;
  if (il.index < 0) return;
  if (il.wallHistory.size() != model.planes.size()) il.wallHistory.assign(model.planes.size(), Vec3{});
  const double move = model.intruder.moveSkin;
  if (pairsRebuilt || !il.valid || norm2(state.position[il.index] - il.positionAtBuild) > move * move)
    buildIntruderList(model, state, work);
}

void remapIntruder(const std::vector<std::int32_t>& newIndex, IntruderList& il) {
  if (il.index < 0) return;
  il.index = newIndex[il.index];
  std::vector<std::pair<std::int32_t, Vec3>> entries;
  for (size_t k = 0; k < il.partner.size(); ++k)
    entries.push_back({newIndex[il.partner[k]], k < il.history.size() ? il.history[k] : Vec3{}});
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (size_t k = 0; k < entries.size(); ++k) {
    il.partner[k] = entries[k].first;
    if (k < il.history.size()) il.history[k] = entries[k].second;
  }
}

void addIntruderForces(const Model& model, State& state, Workspace& work) {
  IntruderList& il = work.intruder;
  const int I = il.index;
  if (I < 0) return;
  const bool history = model.tangentialHistory;
  const double dt = model.particleTimeStep;
  const Vec3 pI = state.position[I];
  const double rI = state.radius[I];
  const int sI = state.species[I];
  Vec3 fI{}, tI{};
  double maxRatio = work.maxOverlapRatio;
  // eqs. 2.2-2.9 with every partner, the intruder as body a
  for (size_t k = 0; k < il.partner.size(); ++k) {
    const int j = il.partner[k];
    const Vec3 d = state.position[j] - pI;
    const double sum = rI + state.radius[j], d2 = norm2(d);
    Vec3 none{};
    Vec3& xi = history ? il.history[k] : none;
    if (d2 >= sum * sum) {
      if (history) xi = {};
      continue;
    }
    const double dist = std::sqrt(d2);
    const Vec3 n = (1.0 / dist) * d;
    const double overlap = sum - dist, rj = state.radius[j];
    maxRatio = std::max(maxRatio, overlap / (2 * std::min(rI, rj)));
    const Vec3 vRel = state.velocity[I] - state.velocity[j] + cross(rI * state.angularVelocity[I] + rj * state.angularVelocity[j], n);
    const double sqrtMeff = std::sqrt(1.0 / (state.invMass[I] + state.invMass[j]));
    const Vec3 f = contactLaw(model.pair(sI, state.species[j]), n, overlap, vRel, sqrtMeff, xi, dt, history);
    fI += f;
    state.force[j] -= f;
    if (history) {
      const Vec3 arm = cross(n, f);
      tI += rI * arm;
      state.torque[j] += rj * arm;
    }
  }
  // eq. 2.10 with the walls (the guide faces excluded)
  for (size_t p = 0; p < model.planes.size(); ++p) {
    const Plane& pl = model.planes[p];
    if (guideFace(model, pl)) continue;
    const double gap = dot(pl.normal, pI) - pl.offset;
    Vec3& xi = il.wallHistory[p];
    if (gap >= rI) {
      xi = {};
      continue;
    }
    const Vec3 n = -pl.normal;
    const double overlap = rI - gap;
    maxRatio = std::max(maxRatio, overlap / (2 * rI));
    const Vec3 vRel = state.velocity[I] + cross(rI * state.angularVelocity[I], n);
    const Vec3 f = contactLaw(model.wallPairs[sI], n, overlap, vRel, std::sqrt(1.0 / state.invMass[I]), xi, dt, history);
    fI += f;
    work.planeForce[p] -= f;
    if (history) tI += rI * cross(n, f);
  }
  if (model.intruder.guided) fI.y = 0;  // the frictionless guides take the y force
  state.force[I] += fI;
  state.torque[I] += tI;
  work.maxOverlapRatio = maxRatio;
}

void constrainIntruder(const Model& model, State& state, const Workspace& work) {
  const int I = work.intruder.index;
  if (I < 0) return;
  const Intruder& in = model.intruder;
  if (!state.intruderReleased) {
    if (state.time < in.releaseTime) {  // held still until the release
      state.position[I] = in.position;
      state.velocity[I] = {};
      state.angularVelocity[I] = {};
      return;
    }
    Vec3 start = in.position;
    if (in.surfaceGap >= 0) {
      double top = -1e300;
      for (int i = 0; i < state.nParticles; ++i)
        if (i != I && state.invMass[i] > 0) top = std::max(top, state.position[i].z + state.radius[i]);
      start.z = top + state.radius[I] + in.surfaceGap;
    }
    state.position[I] = start;
    state.velocity[I] = in.velocity;
    state.angularVelocity[I] = {};
    state.intruderReleased = true;
  }
  if (in.guided) {
    state.position[I].y = in.position.y;
    state.velocity[I].y = 0;
  }
}

std::vector<std::int32_t> intruderPartnersBruteForce(const State& state, int I, double reach) {
  std::vector<std::int32_t> out;
  for (int j = 0; j < state.nParticles; ++j) {
    if (j == I) continue;
    const double cut = state.radius[I] + state.radius[j] + reach;
    if (norm2(state.position[j] - state.position[I]) < cut * cut) out.push_back(j);
  }
  return out;
}

}  // namespace vibrobed::sim
