// Particle integration (thesis eqs. 2.15-2.17; velocity Verlet as an option). Glued particles
// (invMass 0, velocity 0) stay where they are without a branch: fixed to the box, the frame we
// integrate in. The displacements the neighbor-list criteria need are measured on the way.
#include "sim/dem/integrate.h"

#include <algorithm>

#include <omp.h>

#include "sim/dem/integrate_wide.h"
#include "sim/dem/neighbor_list.h"

namespace vibrobed::sim {

#pragma omp declare reduction(bounds : DisplacementBounds : omp_out.merge(omp_in)) initializer(omp_priv = DisplacementBounds{})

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
  const Vec3* x0 = work.neighbors.positionAtBuild.data();
  const Vec3* xw = work.walls.positionAtBuild.data();
  const int intruder = work.intruder.index;  // has its own list criterion (intruder.cpp)
  DisplacementBounds b;
  if (work.wideContacts) {  // the same loop eight particles at a time (sim/dem/integrate_wide.h)
    const int nThreads = work.nThreads;
    std::vector<WideBounds>& part = work.threadBounds;
    part.resize(nThreads);
#pragma omp parallel num_threads(nThreads)
    {
      const int tid = omp_get_thread_num();
      const ParticleRange range = staticRange(n, tid, nThreads);
      IntegrateArrays a;
      a.position = &x[0].x;
      a.velocity = &v[0].x;
      a.angularVelocity = &w[0].x;
      a.force = &f[0].x;
      a.torque = &t[0].x;
      a.invMass = im;
      a.invInertia = ii;
      a.positionAtBuild = &x0[0].x;
      a.wallPositionAtBuild = &xw[0].x;
      a.dt = dt;
      a.begin = range.begin;
      a.end = range.end;
      a.skip = intruder;
      part[tid] = integrateAvx512(a);
    }
    for (const WideBounds& p : part)  // in thread order
      b.merge({{p.lo[0], p.lo[1], p.lo[2]}, {p.hi[0], p.hi[1], p.hi[2]}, p.pair2, p.wall2});
  } else {
#pragma omp parallel for num_threads(work.nThreads) schedule(static) reduction(bounds : b)
    for (int i = 0; i < n; ++i) {
      v[i] += (dt * im[i]) * f[i];  // eq. 2.15
      x[i] += dt * v[i];            // eq. 2.16
      w[i] += (dt * ii[i]) * t[i];  // eq. 2.17
      if (i != intruder) b.add(x[i] - x0[i], x[i] - xw[i]);
    }
  }
  storeDisplacementBounds(b, work);
}

void verletKickDrift(const Model& model, State& state, Workspace& work) {
  const double dt = model.particleTimeStep;
  const int n = state.nParticles;
  const Vec3* x0 = work.neighbors.positionAtBuild.data();
  const Vec3* xw = work.walls.positionAtBuild.data();
  const int intruder = work.intruder.index;
  DisplacementBounds b;
#pragma omp parallel for num_threads(work.nThreads) schedule(static) reduction(bounds : b)
  for (int i = 0; i < n; ++i) {
    state.velocity[i] += (0.5 * dt * state.invMass[i]) * state.force[i];
    state.angularVelocity[i] += (0.5 * dt * state.invInertia[i]) * state.torque[i];
    state.position[i] += dt * state.velocity[i];
    if (i != intruder) b.add(state.position[i] - x0[i], state.position[i] - xw[i]);
  }
  storeDisplacementBounds(b, work);
}

void verletKick(const Model& model, State& state, Workspace& work) {
  const double dt = model.particleTimeStep;
  const int n = state.nParticles;
#pragma omp parallel for num_threads(work.nThreads) schedule(static)
  for (int i = 0; i < n; ++i) {
    state.velocity[i] += (0.5 * dt * state.invMass[i]) * state.force[i];
    state.angularVelocity[i] += (0.5 * dt * state.invInertia[i]) * state.torque[i];
  }
}

}  // namespace vibrobed::sim
