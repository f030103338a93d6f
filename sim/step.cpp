// step(): the stages of one gas step DT in the thesis order (fig. 2.13, appendix C).
//  1. for each particle sub-step Delta t (particleStepsPerGasStep of them):
//     a. neighbor list, rebuilt when a particle moved more than half the skin (eq. 2.21)
//     b. body forces m (g - a_box(t)) in the particle frame (eq. 2.1; m g when the bottom is fixed in the lab)
//     c. contact forces, particle-particle (eqs. 2.2-2.9) and particle-wall (eq. 2.10), then the
//        intruder's (thesis ch. 6: its own list, walls without the guide faces)
//     d. gas drag and pressure-gradient force (eqs. 2.11-2.13), when the gas is enabled
//     e. integration (eqs. 2.15-2.17, or velocity Verlet); the intruder held, released or guided
//  2. void fraction (eq. 2.14) and the gas solve over DT (eqs. 2.25-2.38), when the gas is enabled
//  3. checkState: NaN, overlap, escape, energy (every DT; every 16 steps without gas)
#include "sim/step.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "sim/check.h"
#include "sim/dem/contacts_wide.h"
#include "sim/coupling/drag.h"
#include "sim/coupling/void_fraction.h"
#include "sim/dem/forces.h"
#include "sim/dem/integrate.h"
#include "sim/dem/intruder.h"
#include "sim/dem/neighbor_list.h"
#include "sim/gas/flow_solver.h"

namespace vibrobed::sim {

namespace {

constexpr int kParticlesPerThread = 2000;
constexpr int kCheckEvery = 16;

using Clock = std::chrono::steady_clock;
double since(Clock::time_point& t0) {
  const Clock::time_point t1 = Clock::now();
  const double s = std::chrono::duration<double>(t1 - t0).count();
  t0 = t1;
  return s;
}

void computeForces(const Model& model, State& state, Workspace& work, Clock::time_point& t0) {
  Profile& prof = work.profile;
  if (updateNeighborList(model, state, work)) ++prof.rebuilds;
  prof.neighborList += since(t0);
  clearForcesAddBody(model, state, work);
  prof.bodyForces += since(t0);
  addContactForces(model, state, work);
  prof.contacts += since(t0);
  addWallForces(model, state, work);
  work.peakOverlapRatio = std::max(work.peakOverlapRatio, work.maxOverlapRatio);  // checked every DT / 16 steps
  prof.walls += since(t0);
  if (work.intruder.index >= 0) {
    addIntruderForces(model, state, work);
    prof.contacts += since(t0);
  }
  if (model.gas.enabled) {
    addDragForces(model, state, work);  // eqs. 2.11-2.13 and -V grad p, held over the gas step
    prof.drag += since(t0);
  }
}

}  // namespace

void prepareWorkspace(const Model& model, State& state, Workspace& work, int nThreads) {
  { Workspace fresh; std::swap(work, fresh); }  // a clean workspace (the old buffers go with fresh)
  // small systems gain nothing from threads (fork/join costs more than the work)
  work.nThreads = std::max(1, std::min(nThreads, state.nParticles / kParticlesPerThread));
  // a speed no run reaches: 100 x (fastest initial particle + plate speed + free fall over the box)
  double v0 = 0;
  for (const Vec3& v : state.velocity) v0 = std::max(v0, norm(v));
  if (model.intruder.enabled) v0 = std::max(v0, norm(model.intruder.velocity));
  const double vPlate = model.vibration.amplitude * model.vibration.omega();
  work.speedLimit = 100.0 * (v0 + vPlate + std::sqrt(2 * norm(model.gravity) * model.box.size.z) + 1e-3);
  work.intruder.index = findIntruder(model, state);
  work.wideContacts = wideContactsAvailable();  // before the first build: the list then carries its owners
  updateNeighborList(model, state, work, true);
}

void step(const Model& model, State& state, Workspace& work) {
  Profile& prof = work.profile;
  Clock::time_point start = Clock::now(), t0 = start;
  for (int sub = 0; sub < model.particleStepsPerGasStep; ++sub) {
    if (model.integrator == Integrator::FirstOrder) {
      computeForces(model, state, work, t0);
      integrateParticles(model, state, work);
      state.time += model.particleTimeStep;
      constrainIntruder(model, state, work);
    } else {
      if (!work.forcesValid) computeForces(model, state, work, t0);
      verletKickDrift(model, state, work);
      state.time += model.particleTimeStep;
      computeForces(model, state, work, t0);
      verletKick(model, state, work);
      constrainIntruder(model, state, work);
      work.forcesValid = true;
    }
    prof.integrate += since(t0);
    ++state.step;
    ++prof.steps;
  }
  if (model.gas.enabled) {
    computeVoidFraction(model, state, work);  // eq. 2.14, and the drag coefficients onto the faces
    prof.voidFraction += since(t0);
    solveGas(model, state, work);             // eqs. 2.25-2.38 over [t - DT, t]
    prof.gas += since(t0);
    ++prof.gasSteps;
  }
  // the gas step is the check interval; without gas every kCheckEvery particle steps
  if (model.gas.enabled || state.step % kCheckEvery == 0) {
    checkState(model, state, work);
    work.peakOverlapRatio = 0;
  }
  prof.check += since(t0);
  prof.total += std::chrono::duration<double>(Clock::now() - start).count();
}

unsigned long long stateHash(const State& state) {
  // FNV-1a over the raw bytes of the particle arrays
  unsigned long long h = 1469598103934665603ull;
  auto mix = [&h](const void* data, size_t bytes) {
    const unsigned char* p = static_cast<const unsigned char*>(data);
    for (size_t k = 0; k < bytes; ++k) h = (h ^ p[k]) * 1099511628211ull;
  };
  mix(state.position.data(), state.position.size() * sizeof(Vec3));
  mix(state.velocity.data(), state.velocity.size() * sizeof(Vec3));
  mix(state.angularVelocity.data(), state.angularVelocity.size() * sizeof(Vec3));
  mix(state.id.data(), state.id.size() * sizeof(std::int32_t));
  return h;
}

}  // namespace vibrobed::sim
