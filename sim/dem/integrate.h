// Particle time integration: the thesis's first-order scheme (eqs. 2.15-2.17) or velocity Verlet.
#pragma once
#include "sim/model.h"
#include "sim/state.h"
#include "sim/workspace.h"

namespace vibrobed::sim {

// First order: v += a dt, r += v dt, w += Theta dt (eqs. 2.15-2.17).
// Velocity Verlet: call with `half` = true before the forces of the new position are known
// (kick half, drift), then `finish` after them (kick half).
void integrateParticles(const Model& model, State& state, Workspace& work);
void verletKickDrift(const Model& model, State& state, Workspace& work);
void verletKick(const Model& model, State& state, Workspace& work);

}  // namespace vibrobed::sim
