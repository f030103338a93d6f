// One gas step DT of the coupled model (thesis fig. 2.13): the particle sub-steps, then the gas.
#pragma once
#include "sim/model.h"
#include "sim/state.h"
#include "sim/workspace.h"

namespace vibrobed::sim {

// Sets the thread count and allocates what the model needs. Call once before step().
void prepareWorkspace(const Model& model, State& state, Workspace& work, int nThreads);

// Advances the state by model.particleStepsPerGasStep particle steps (= one gas step DT).
// Throws Instability when a check fails (the state is then that of the failing step).
void step(const Model& model, State& state, Workspace& work);

// Hash of the particle arrays (positions, velocities, angular velocities) for determinism tests.
unsigned long long stateHash(const State& state);

}  // namespace vibrobed::sim
