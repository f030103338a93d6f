// Cell list + half Verlet list with skin (thesis §2.2.5, eq. 2.21), rebuilt when the largest
// displacement since the last build exceeds half the skin; tangential history carried over.
#pragma once
#include <algorithm>

#include "sim/model.h"
#include "sim/state.h"
#include "sim/workspace.h"

namespace vibrobed::sim {

// Rebuilds the lists if needed (or if `force`), re-sorting particle memory by cell every
// model.sortEveryRebuilds builds. Returns true when it rebuilt.
bool updateNeighborList(const Model& model, State& state, Workspace& work, bool force = false);

// Displacements since the last builds. Pair lists only see relative motion: they stay valid while
// every displacement d lies within skin/2 of one common vector c, here c = 0 or the centre of the
// displacements' bounding box, whichever is closer (so a bed moving as a whole does not force
// rebuilds). Walls are fixed: the wall list needs |d| <= skin/2.
struct DisplacementBounds {
  Vec3 lo{}, hi{};      // per-component min / max of x - positionAtBuild (pairs) [m]
  double pair2 = 0;     // max |x - positionAtBuild|^2 [m^2]
  double wall2 = 0;     // max |x - walls.positionAtBuild|^2 [m^2]
  void add(const Vec3& d, const Vec3& dWall) {
    pair2 = std::max(pair2, norm2(d));
    lo = {std::min(lo.x, d.x), std::min(lo.y, d.y), std::min(lo.z, d.z)};
    hi = {std::max(hi.x, d.x), std::max(hi.y, d.y), std::max(hi.z, d.z)};
    wall2 = std::max(wall2, norm2(dWall));
  }
  void merge(const DisplacementBounds& o) {
    lo = {std::min(lo.x, o.lo.x), std::min(lo.y, o.lo.y), std::min(lo.z, o.lo.z)};
    hi = {std::max(hi.x, o.hi.x), std::max(hi.y, o.hi.y), std::max(hi.z, o.hi.z)};
    pair2 = std::max(pair2, o.pair2);
    wall2 = std::max(wall2, o.wall2);
  }
};
// Per-entry owner and (R_i + R_j)^2 of the AVX-512 touching pass (empty unless work.wideContacts),
// and the contact loop's owner ranges per thread balanced on entries: part of every build, and
// redone when a checkpoint's lists are loaded (sim/checkpoint.h).
void setEntryOwners(const State& state, Workspace& work);
void balanceListThreads(Workspace& work);

// What the integration measured, for the next updateNeighborList.
void storeDisplacementBounds(const DisplacementBounds& bounds, Workspace& work);

}  // namespace vibrobed::sim
