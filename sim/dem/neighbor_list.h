// Cell list + half Verlet list with skin (thesis §2.2.5, eq. 2.21), rebuilt when the largest
// displacement since the last build exceeds half the skin; tangential history carried over.
#pragma once
#include "sim/model.h"
#include "sim/state.h"
#include "sim/workspace.h"

namespace vibrobed::sim {

// Rebuilds the lists if needed (or if `force`), re-sorting particle memory by cell every
// model.sortEveryRebuilds builds. Returns true when it rebuilt.
bool updateNeighborList(const Model& model, State& state, Workspace& work, bool force = false);

// Largest displacement since the last build [m].
double maxDisplacementSinceBuild(const State& state, const Workspace& work);

}  // namespace vibrobed::sim
