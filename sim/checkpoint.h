// Checkpoint / restart of a run: the State and the parts of the Workspace that carry over from one
// step to the next (neighbor, wall, cell and intruder lists with their tangential springs, list
// build counters, the energy bound, Verlet's F(t)), as a byte archive. Everything else is scratch.
// A run resumed from it continues bit for bit as the run that was never stopped, on any thread
// count (the step's results do not depend on it).
#pragma once
#include "sim/archive.h"
#include "sim/model.h"
#include "sim/state.h"
#include "sim/workspace.h"

namespace vibrobed::sim {

// Writes the State and the carried-over Workspace.
void saveSimulation(ArchiveWriter& out, const State& state, const Workspace& work);

// Replaces state with the archived one and work with a workspace for nThreads holding the archived
// lists (checked against the particles and the model's planes); work.profile is kept. Throws
// CheckpointError for an archive that does not fit.
void loadSimulation(ArchiveReader& in, const Model& model, State& state, Workspace& work, int nThreads);

}  // namespace vibrobed::sim
