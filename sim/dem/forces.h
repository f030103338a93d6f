// Particle force stages of step(): body forces, particle-particle and particle-wall contacts.
#pragma once
#include "sim/model.h"
#include "sim/state.h"
#include "sim/workspace.h"

namespace vibrobed::sim {

// force = m (g - a_frame(t)) in the particle frame (eq. 2.1; a_box, or 0 when the bottom plate is
// fixed in the lab: sim/particle_frame.h), torque = 0; glued particles get nothing.
void clearForcesAddBody(const Model& model, State& state, const Workspace& work);
// eqs. 2.2-2.9 over the half neighbor list, OpenMP with per-thread buffers (deterministic).
void addContactForces(const Model& model, State& state, Workspace& work);
// eq. 2.10: walls as bodies of infinite mass and radius, fixed in the particle frame or moving with
// their own velocity (Plane::motion; the contact law takes the relative velocity).
void addWallForces(const Model& model, State& state, Workspace& work);

}  // namespace vibrobed::sim
