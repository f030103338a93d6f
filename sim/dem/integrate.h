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

// The particles [begin, end) that schedule(static) gives thread t of nThreads over n: the AVX-512
// loops over particles keep the partition of the scalar ones (and so their cache lines).
struct ParticleRange {
  int begin, end;
};
inline ParticleRange staticRange(int n, int t, int nThreads) {
  const int q = n / nThreads, r = n % nThreads, begin = t * q + (t < r ? t : r);
  return {begin, begin + q + (t < r)};
}

}  // namespace vibrobed::sim
