// Neighbor search (thesis §2.2.5, eq. 2.21): cell list, half Verlet list in CSR form with the
// tangential-spring history attached to its entries, spatial re-sort of particle memory.
#include "sim/dem/neighbor_list.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <omp.h>

#include "sim/dem/intruder.h"
#include "sim/particle_frame.h"

namespace vibrobed::sim {

namespace {

// a contact that had tangential history: (owner, partner) in current indices, owner < partner
struct OldContact {
  std::int32_t owner, partner;
  Vec3 xi;
};
struct OldWall {
  std::int32_t particle, plane;
  Vec3 xi;
};

// cell of a coordinate in cell units, clamped in floating point (a far or non-finite position
// lands in an edge cell; checkState reports it after the step)
int clampedCell(double u, int n) {
  if (!(u > 0)) return 0;
  if (u >= n - 1) return n - 1;
  return static_cast<int>(u);
}

void buildCells(const Model& model, const State& state, Workspace& work) {
  CellGrid& g = work.cells;
  // one cell size from the largest small particle: the intruder has its own list (intruder.cpp)
  double rMax = 0;
  for (int i = 0; i < state.nParticles; ++i)
    if (i != work.intruder.index) rMax = std::max(rMax, state.radius[i]);
  const Vec3 L = model.box.size;
  double reach = 2 * rMax + model.neighborSkin;
  // cells of at least the reach; coarser when a box with few or tiny particles would need more
  // than kMaxCells of them (a coarser grid finds the same pairs)
  constexpr double kMaxCells = 5e7;
  const double cells = (L.x / reach + 2) * (L.y / reach + 2) * (L.z / reach + 2);
  if (cells > kMaxCells) reach *= std::cbrt(cells / kMaxCells) * 1.01;
  // particles may sit slightly outside the box (extra planes, overlap): pad by one cell
  g.cellSize = reach;
  g.origin = {-reach, -reach, -reach};
  g.nx = std::max(1, static_cast<int>((L.x + 2 * reach) / reach));
  g.ny = std::max(1, static_cast<int>((L.y + 2 * reach) / reach));
  g.nz = std::max(1, static_cast<int>((L.z + 2 * reach) / reach));
  const int nCells = g.nx * g.ny * g.nz;
  g.cellStart.assign(nCells + 1, 0);
  g.cellOf.resize(state.nParticles);
  const double inv = 1.0 / g.cellSize;
  for (int i = 0; i < state.nParticles; ++i) {
    const Vec3 p = state.position[i] - g.origin;
    const int cx = clampedCell(p.x * inv, g.nx), cy = clampedCell(p.y * inv, g.ny), cz = clampedCell(p.z * inv, g.nz);
    g.cellOf[i] = (cz * g.ny + cy) * g.nx + cx;
    ++g.cellStart[g.cellOf[i] + 1];
  }
  for (int c = 0; c < nCells; ++c) g.cellStart[c + 1] += g.cellStart[c];
  g.items.resize(state.nParticles);
  std::vector<std::int32_t> fill(g.cellStart.begin(), g.cellStart.end() - 1);
  for (int i = 0; i < state.nParticles; ++i) g.items[fill[g.cellOf[i]]++] = i;
}

template <typename T>
void permute(std::vector<T>& v, const std::vector<std::int32_t>& order) {
  std::vector<T> out(v.size());
  for (size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
}

// re-orders all per-particle arrays by cell (z-major), for cache locality
void sortByCell(State& state, Workspace& work, std::vector<OldContact>& contacts, std::vector<OldWall>& walls) {
  const std::vector<std::int32_t> order = work.cells.items;  // new index k holds old particle order[k]
  std::vector<std::int32_t> newIndex(state.nParticles);
  for (int k = 0; k < state.nParticles; ++k) newIndex[order[k]] = k;
  permute(state.position, order);
  permute(state.velocity, order);
  permute(state.angularVelocity, order);
  permute(state.force, order);
  permute(state.torque, order);
  permute(state.radius, order);
  permute(state.invMass, order);
  permute(state.invInertia, order);
  permute(state.species, order);
  permute(state.id, order);
  // gas coupling data held over the current gas step (coupling/drag.cpp)
  GasState& gas = state.gas;
  auto permuteIfSized = [&](auto& v) {
    if (static_cast<int>(v.size()) == state.nParticles) permute(v, order);
  };
  permuteIfSized(gas.dragCoefficient);
  permuteIfSized(gas.couplingPosition);
  permuteIfSized(gas.couplingVelocity);
  permuteIfSized(gas.particleForce);
  permuteIfSized(gas.particleDrag);
  work.gas.particleWeights.start.clear();  // rebuilt from couplingPosition when next needed
  for (OldContact& c : contacts) {
    const std::int32_t a = newIndex[c.owner], b = newIndex[c.partner];
    if (a < b) c.owner = a, c.partner = b;
    else c.owner = b, c.partner = a, c.xi = -c.xi;  // the spring seen from the other particle
  }
  std::sort(contacts.begin(), contacts.end(),
            [](const OldContact& x, const OldContact& y) { return x.owner != y.owner ? x.owner < y.owner : x.partner < y.partner; });
  for (OldWall& w : walls) w.particle = newIndex[w.particle];
  std::sort(walls.begin(), walls.end(),
            [](const OldWall& x, const OldWall& y) { return x.particle != y.particle ? x.particle < y.particle : x.plane < y.plane; });
  remapIntruder(newIndex, work.intruder);
  // cell items now refer to the new order
  for (int k = 0; k < state.nParticles; ++k) work.cells.items[k] = k;
  permute(work.cells.cellOf, order);
}

}  // namespace

void setEntryOwners(const State& state, Workspace& work) {
  // the owner of every entry: the AVX-512 touching pass runs over the entries, not owner by owner
  // and its touching distance squared (radii do not change during a run)
  NeighborList& nl = work.neighbors;
  const int n = static_cast<int>(nl.start.size()) - 1;
  const bool owners = work.wideContacts;
  nl.owner.resize(owners ? nl.partner.size() : 0);
  nl.touchDistance2.resize(owners ? nl.partner.size() : 0);
  if (!owners) return;
#pragma omp parallel for num_threads(work.nThreads) schedule(static)
  for (int i = 0; i < n; ++i)
    for (int k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const double sum = state.radius[i] + state.radius[nl.partner[k]];
      nl.owner[k] = i;
      nl.touchDistance2[k] = sum * sum;
    }
}

void balanceListThreads(Workspace& work) {
  // owner ranges per thread balanced on entries (the contact loop's static partition)
  NeighborList& nl = work.neighbors;
  const int n = static_cast<int>(nl.start.size()) - 1, nThreads = work.nThreads;
  nl.threadBegin.assign(nThreads + 1, n);
  nl.threadBegin[0] = 0;
  const long long total = nl.start[n];
  int i = 0;
  for (int t = 1; t < nThreads; ++t) {
    const long long target = total * t / nThreads;
    while (i < n && nl.start[i] < target) ++i;
    nl.threadBegin[t] = i;
  }
}

namespace {

void buildPairs(const Model& model, const State& state, Workspace& work) {
  NeighborList& nl = work.neighbors;
  const CellGrid& g = work.cells;
  const int n = state.nParticles;
  const int nThreads = work.nThreads;
  // per-thread scratch kept in the workspace: a rebuild allocates only when the lists grow
  std::vector<std::vector<std::int32_t>>& threadPartners = work.buildPartners;
  std::vector<std::vector<std::int32_t>>& threadCounts = work.buildCounts;
  threadPartners.resize(nThreads);
  threadCounts.resize(nThreads);
  std::vector<int>& chunkBegin = work.buildChunks;
  chunkBegin.resize(nThreads + 1);
  for (int t = 0; t <= nThreads; ++t) chunkBegin[t] = static_cast<int>(static_cast<long long>(n) * t / nThreads);
  const double skin = model.neighborSkin;
  const int intruder = work.intruder.index;  // in its own list, never in this one
#pragma omp parallel num_threads(nThreads)
  {
    const int t = omp_get_thread_num();
    std::vector<std::int32_t>& out = threadPartners[t];
    std::vector<std::int32_t>& counts = threadCounts[t];
    counts.assign(chunkBegin[t + 1] - chunkBegin[t], 0);
    // the partners are appended without a branch on the distance test (a candidate is written and
    // kept only if it qualifies); out is kept large enough for every candidate of a cell
    size_t used = 0, room = out.size();
    std::int32_t* dst = out.data();
    const std::int32_t* items = g.items.data();
    const std::int32_t* cellStart = g.cellStart.data();
    const double* invMass = state.invMass.data();
    const double* radius = state.radius.data();
    const Vec3* position = state.position.data();
    for (int i = chunkBegin[t]; i < chunkBegin[t + 1]; ++i) {
      const int c = g.cellOf[i];
      const int cx = c % g.nx, cy = (c / g.nx) % g.ny, cz = c / (g.nx * g.ny);
      const Vec3 pi = position[i];
      const double ri = radius[i];
      const bool fixedI = invMass[i] == 0;
      const size_t first = used;
      for (int dz = -1; dz <= 1 && i != intruder; ++dz) {
        const int z = cz + dz;
        if (z < 0 || z >= g.nz) continue;
        for (int dy = -1; dy <= 1; ++dy) {
          const int y = cy + dy;
          if (y < 0 || y >= g.ny) continue;
          const int row = (z * g.ny + y) * g.nx;
          const int x0 = std::max(cx - 1, 0), x1 = std::min(cx + 1, g.nx - 1);
          for (int cell = row + x0; cell <= row + x1; ++cell) {
            // a cell's items are ascending: start past i (partners j > i only). Between re-sorts most
            // cells lie wholly below or above i, which the ends tell without a search
            const std::int32_t* begin = items + cellStart[cell];
            const std::int32_t* end = items + cellStart[cell + 1];
            if (begin == end || end[-1] <= i) continue;
            const std::int32_t* it = *begin > i ? begin : std::upper_bound(begin, end, i);
            if (room < used + (end - it)) {
              out.resize(2 * (used + (end - it)) + 1024);
              dst = out.data();
              room = out.size();
            }
            for (; it != end; ++it) {
              const int j = *it;
              const double cut = ri + radius[j] + skin;
              // two glued particles never interact; the intruder has its own list
              const bool keep = !((fixedI & (invMass[j] == 0)) | (j == intruder)) & (norm2(position[j] - pi) < cut * cut);
              dst[used] = j;
              used += keep;
            }
          }
        }
      }
      std::sort(dst + first, dst + used);
      counts[i - chunkBegin[t]] = static_cast<std::int32_t>(used - first);
    }
    out.resize(used);
  }
  nl.start.assign(n + 1, 0);
  nl.partner.clear();
  for (int t = 0; t < nThreads; ++t) {
    for (int k = 0; k < static_cast<int>(threadCounts[t].size()); ++k)
      nl.start[chunkBegin[t] + k + 1] = threadCounts[t][k];
    nl.partner.insert(nl.partner.end(), threadPartners[t].begin(), threadPartners[t].end());
  }
  for (int i = 0; i < n; ++i) nl.start[i + 1] += nl.start[i];
  // sqrt(m_eff) per pair, eq. 2.9 (glued partners have infinite mass): the kernel only looks it up
  nl.sqrtReducedMass.resize(nl.partner.size());
#pragma omp parallel for num_threads(nThreads) schedule(static)
  for (int i = 0; i < n; ++i)
    for (int k = nl.start[i]; k < nl.start[i + 1]; ++k)
      nl.sqrtReducedMass[k] = std::sqrt(1.0 / (state.invMass[i] + state.invMass[nl.partner[k]]));
  setEntryOwners(state, work);
  balanceListThreads(work);
}

void buildWalls(const Model& model, const State& state, Workspace& work) {
  WallList& wl = work.walls;
  wl.particle.clear();
  wl.plane.clear();
  wl.sqrtMass.clear();
  for (int i = 0; i < state.nParticles; ++i) {
    if (state.invMass[i] == 0 || i == work.intruder.index) continue;  // the intruder meets walls in intruder.cpp
    for (int p = 0; p < static_cast<int>(model.planes.size()); ++p) {
      const Plane& pl = model.planes[p];
      // a moving plane (Plane::motion) is listed for its closest approach over the stroke
      if (dot(pl.normal, state.position[i]) - pl.offset < state.radius[i] + model.neighborSkin + planeReach(model, pl)) {
        wl.particle.push_back(i);
        wl.plane.push_back(p);
        wl.sqrtMass.push_back(std::sqrt(1.0 / state.invMass[i]));
      }
    }
  }
}

std::vector<OldContact> collectHistory(const Workspace& work) {
  std::vector<OldContact> out;
  const NeighborList& nl = work.neighbors;
  if (nl.history.empty()) return out;
  const int n = static_cast<int>(nl.start.size()) - 1;
  for (int i = 0; i < n; ++i)
    for (int k = nl.start[i]; k < nl.start[i + 1]; ++k)
      if (nl.history[k].x != 0 || nl.history[k].y != 0 || nl.history[k].z != 0)
        out.push_back({i, nl.partner[k], nl.history[k]});
  return out;
}

std::vector<OldWall> collectWallHistory(const Workspace& work) {
  std::vector<OldWall> out;
  const WallList& wl = work.walls;
  for (size_t k = 0; k < wl.history.size(); ++k)
    if (wl.history[k].x != 0 || wl.history[k].y != 0 || wl.history[k].z != 0)
      out.push_back({wl.particle[k], wl.plane[k], wl.history[k]});
  return out;
}

// the merge that carries the tangential springs across rebuilds: both sides sorted by (owner, partner)
void restoreHistory(Workspace& work, const std::vector<OldContact>& contacts) {
  NeighborList& nl = work.neighbors;
  nl.history.assign(nl.partner.size(), Vec3{});
  nl.touched.assign(nl.partner.size(), 0);
  for (const OldContact& c : contacts) {
    const auto begin = nl.partner.begin() + nl.start[c.owner], end = nl.partner.begin() + nl.start[c.owner + 1];
    const auto it = std::lower_bound(begin, end, c.partner);
    if (it != end && *it == c.partner) {
      nl.history[it - nl.partner.begin()] = c.xi;
      nl.touched[it - nl.partner.begin()] = 1;
    }
  }
}

// Without a re-sort the particles keep their indices, so the springs go straight from the previous
// list (work.previous*) to the new one, owner by owner and in parallel: the same result as
// collectHistory + restoreHistory (a spring is carried when it is not zero and its pair is still
// listed; it is then marked touched).
void carryHistory(Workspace& work) {
  NeighborList& nl = work.neighbors;
  const int n = static_cast<int>(nl.start.size()) - 1;
  nl.history.resize(nl.partner.size());
  nl.touched.resize(nl.partner.size());
  const std::int32_t* oldStart = work.previousStart.data();
  const std::int32_t* oldPartner = work.previousPartner.data();
  const Vec3* oldHistory = work.previousHistory.data();
#pragma omp parallel for num_threads(work.nThreads) schedule(static)
  for (int i = 0; i < n; ++i) {
    int o = oldStart[i];
    const int oEnd = oldStart[i + 1];
    for (int k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const std::int32_t j = nl.partner[k];
      while (o < oEnd && oldPartner[o] < j) ++o;
      const bool carried = o < oEnd && oldPartner[o] == j &&
                           (oldHistory[o].x != 0 || oldHistory[o].y != 0 || oldHistory[o].z != 0);
      nl.history[k] = carried ? oldHistory[o] : Vec3{};
      nl.touched[k] = carried;
    }
  }
}

// the same for the wall list, sorted by (particle, plane)
void restoreWallHistory(Workspace& work, const std::vector<OldWall>& walls) {
  WallList& wl = work.walls;
  wl.history.assign(wl.particle.size(), Vec3{});
  wl.touched.assign(wl.particle.size(), 0);
  size_t k = 0;
  for (const OldWall& w : walls) {
    while (k < wl.particle.size() && (wl.particle[k] < w.particle || (wl.particle[k] == w.particle && wl.plane[k] < w.plane))) ++k;
    if (k < wl.particle.size() && wl.particle[k] == w.particle && wl.plane[k] == w.plane) {
      wl.history[k] = w.xi;
      wl.touched[k] = 1;
    }
  }
}

}  // namespace

void storeDisplacementBounds(const DisplacementBounds& b, Workspace& work) {
  // with an intruder the absolute displacement counts: its list relies on |x - x_build| <= skin/2
  work.neighbors.pairDisplacement2 = work.intruder.index >= 0 ? b.pair2 : std::min(b.pair2, 0.25 * norm2(b.hi - b.lo));
  work.walls.maxDisplacement2 = b.wall2;
  work.neighbors.displacementFresh = true;
}

namespace {

DisplacementBounds measureDisplacements(const State& state, const Workspace& work) {
  DisplacementBounds b;
  for (int i = 0; i < state.nParticles; ++i)
    if (i != work.intruder.index)
      b.add(state.position[i] - work.neighbors.positionAtBuild[i], state.position[i] - work.walls.positionAtBuild[i]);
  return b;
}

}  // namespace

bool updateNeighborList(const Model& model, State& state, Workspace& work, bool force) {
  NeighborList& nl = work.neighbors;
  const double half = 0.5 * model.neighborSkin;
  const bool known = nl.valid && static_cast<int>(nl.positionAtBuild.size()) == state.nParticles &&
                     static_cast<int>(work.walls.positionAtBuild.size()) == state.nParticles;
  if (!force && known) {
    if (!nl.displacementFresh) storeDisplacementBounds(measureDisplacements(state, work), work);
    nl.displacementFresh = false;
    if (nl.pairDisplacement2 <= half * half) {
      if (work.intruder.index >= 0) updateIntruderList(model, state, work, false);
      if (work.walls.maxDisplacement2 <= half * half) return false;
      // only the wall list is stale (the bed moved as a whole): rebuild it alone, keeping its springs
      std::vector<OldWall> walls = model.tangentialHistory ? collectWallHistory(work) : std::vector<OldWall>{};
      buildWalls(model, state, work);
      if (model.tangentialHistory) restoreWallHistory(work, walls);
      else work.walls.history.clear();
      work.walls.positionAtBuild = state.position;
      ++work.walls.builds;
      return false;
    }
  }
  nl.displacementFresh = false;
  const bool resort = model.sortEveryRebuilds > 0 && nl.builds % model.sortEveryRebuilds == 0;
  // the pair springs: carried in place when the indices stay (no re-sort), else through a sorted copy
  const bool inPlace = model.tangentialHistory && !resort && nl.valid &&
                       static_cast<int>(nl.start.size()) == state.nParticles + 1 && nl.history.size() == nl.partner.size();
  std::vector<OldContact> contacts = model.tangentialHistory && !inPlace ? collectHistory(work) : std::vector<OldContact>{};
  std::vector<OldWall> walls = model.tangentialHistory ? collectWallHistory(work) : std::vector<OldWall>{};
  if (inPlace) {
    std::swap(nl.start, work.previousStart);
    std::swap(nl.partner, work.previousPartner);
    std::swap(nl.history, work.previousHistory);
  }
  buildCells(model, state, work);
  if (resort) sortByCell(state, work, contacts, walls);
  buildPairs(model, state, work);
  buildWalls(model, state, work);
  if (model.tangentialHistory) {
    if (inPlace) carryHistory(work);
    else restoreHistory(work, contacts);
    restoreWallHistory(work, walls);
  } else {
    nl.history.clear();
    work.walls.history.clear();
  }
  nl.positionAtBuild = state.position;
  work.walls.positionAtBuild = state.position;
  nl.valid = true;
  ++nl.builds;
  ++work.walls.builds;
  if (work.intruder.index >= 0) updateIntruderList(model, state, work, true);
  return true;
}

}  // namespace vibrobed::sim
