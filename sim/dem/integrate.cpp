// Particle integration (thesis eqs. 2.15-2.17; velocity Verlet as an option). Glued particles
// (invMass 0) stay where they are: fixed to the box, which is the frame we integrate in.
#include "sim/dem/integrate.h"

namespace vibrobed::sim {

void integrateParticles(const Model& model, State& state, Workspace& work) {
  const double dt = model.particleTimeStep;
  const int n = state.nParticles;
  Vec3* x = state.position.data();
  Vec3* v = state.velocity.data();
  Vec3* w = state.angularVelocity.data();
  const Vec3* f = state.force.data();
  const Vec3* t = state.torque.data();
  const double* im = state.invMass.data();
  const double* ii = state.invInertia.data();
#pragma omp parallel for num_threads(work.nThreads) schedule(static)
  for (int i = 0; i < n; ++i) {
    if (im[i] == 0) continue;
    v[i] += (dt * im[i]) * f[i];  // eq. 2.15
    x[i] += dt * v[i];            // eq. 2.16
    w[i] += (dt * ii[i]) * t[i];  // eq. 2.17
  }
}

void verletKickDrift(const Model& model, State& state, Workspace& work) {
  const double dt = model.particleTimeStep;
  const int n = state.nParticles;
#pragma omp parallel for num_threads(work.nThreads) schedule(static)
  for (int i = 0; i < n; ++i) {
    if (state.invMass[i] == 0) continue;
    state.velocity[i] += (0.5 * dt * state.invMass[i]) * state.force[i];
    state.angularVelocity[i] += (0.5 * dt * state.invInertia[i]) * state.torque[i];
    state.position[i] += dt * state.velocity[i];
  }
}

void verletKick(const Model& model, State& state, Workspace& work) {
  const double dt = model.particleTimeStep;
  const int n = state.nParticles;
#pragma omp parallel for num_threads(work.nThreads) schedule(static)
  for (int i = 0; i < n; ++i) {
    if (state.invMass[i] == 0) continue;
    state.velocity[i] += (0.5 * dt * state.invMass[i]) * state.force[i];
    state.angularVelocity[i] += (0.5 * dt * state.invInertia[i]) * state.torque[i];
  }
}

}  // namespace vibrobed::sim
