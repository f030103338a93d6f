// Particle-particle contacts (thesis eqs. 2.2-2.9) and wall contacts (eq. 2.10), one contact law.
#include <algorithm>
#include <cmath>

#include <omp.h>

#include "sim/dem/contact_law.h"
#include "sim/dem/forces.h"
#include "sim/particle_frame.h"

namespace vibrobed::sim {

void clearForcesAddBody(const Model& model, State& state, const Workspace& work) {
  const BoxMotion frame = particleFrameAt(model, state.time);
  const Vec3 g = model.gravity - Vec3{0, 0, frame.a};  // particle frame: g - a_box(t), eq. 2.1 (g when the bottom is fixed)
  const int n = state.nParticles;
  // the same static partition as the contact reduction and the integration: each thread keeps
  // its particles' cache lines
#pragma omp parallel for num_threads(work.nThreads) schedule(static)
  for (int i = 0; i < n; ++i) {
    const double im = state.invMass[i];
    state.force[i] = im > 0 ? (1.0 / im) * g : Vec3{};
    state.torque[i] = {};
  }
}

namespace {

template <bool kHistory>
double contactLoop(const Model& model, State& state, Workspace& work, int t, Vec3* force, Vec3* torque) {
  const NeighborList& nl = work.neighbors;
  const Vec3* pos = state.position.data();
  const Vec3* vel = state.velocity.data();
  const Vec3* omega = state.angularVelocity.data();
  const double* rad = state.radius.data();
  const std::int32_t* sp = state.species.data();
  const std::int32_t* partner = nl.partner.data();
  const double* sqrtMeff = nl.sqrtReducedMass.data();
  Vec3* hist = kHistory ? work.neighbors.history.data() : nullptr;
  const double dt = model.particleTimeStep;
  const int nS = model.nSpecies;
  double maxRatio = 0;
  for (int i = nl.threadBegin[t]; i < nl.threadBegin[t + 1]; ++i) {
    const Vec3 pi = pos[i];
    const double ri = rad[i];
    Vec3 fi{}, ti{};
    for (int k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const int j = partner[k];
      const Vec3 d = pos[j] - pi;
      const double sum = ri + rad[j];
      const double d2 = norm2(d);
      if (d2 >= sum * sum) {
        if (kHistory && (hist[k].x != 0 || hist[k].y != 0 || hist[k].z != 0)) hist[k] = {};  // contact broken: spring released
        continue;
      }
      const double dist = std::sqrt(d2);
      const Vec3 n = (1.0 / dist) * d;  // eq. 2.3
      const double overlap = sum - dist;
      maxRatio = std::max(maxRatio, overlap / (2 * std::min(ri, rad[j])));
      // contact-point velocity of i relative to j
      const Vec3 vRel = vel[i] - vel[j] + cross(ri * omega[i] + rad[j] * omega[j], n);
      Vec3 dummy{};
      const ContactResult c = contactLaw(model.pairs[sp[i] * nS + sp[j]], n, overlap, vRel, sqrtMeff[k],
                                         kHistory ? hist[k] : dummy, dt, kHistory);
      fi += c.force;
      force[j] -= c.force;
      if (kHistory) {
        const Vec3 arm = cross(n, c.force);  // torques R_i n x F and R_j n x F
        ti += ri * arm;
        torque[j] += rad[j] * arm;
      }
    }
    force[i] += fi;
    torque[i] += ti;
  }
  return maxRatio;
}

}  // namespace

void addContactForces(const Model& model, State& state, Workspace& work) {
  const int nThreads = work.nThreads;
  const int n = state.nParticles;
  if (static_cast<int>(work.threadForce.size()) != nThreads) {
    work.threadForce.assign(nThreads, {});
    work.threadTorque.assign(nThreads, {});
  }
  std::vector<double> ratio(nThreads, 0.0);
#pragma omp parallel num_threads(nThreads)
  {
    const int t = omp_get_thread_num();
    Vec3* force = state.force.data();
    Vec3* torque = state.torque.data();
    const int begin = work.neighbors.threadBegin[t];
    if (t > 0) {
      // thread t only touches particles >= its first owner (partners j > i): clear that tail
      std::vector<Vec3>& bf = work.threadForce[t];
      std::vector<Vec3>& bt = work.threadTorque[t];
      bf.resize(n);
      bt.resize(n);
      std::fill(bf.begin() + begin, bf.end(), Vec3{});
      std::fill(bt.begin() + begin, bt.end(), Vec3{});
      force = bf.data();
      torque = bt.data();
    }
    ratio[t] = model.tangentialHistory ? contactLoop<true>(model, state, work, t, force, torque)
                                       : contactLoop<false>(model, state, work, t, force, torque);
#pragma omp barrier
    // reduction in fixed thread order, parallel over particles
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) {
      for (int s = 1; s < nThreads; ++s) {
        if (i < work.neighbors.threadBegin[s]) break;
        state.force[i] += work.threadForce[s][i];
        state.torque[i] += work.threadTorque[s][i];
      }
    }
  }
  work.maxOverlapRatio = *std::max_element(ratio.begin(), ratio.end());
}

namespace {

// kMoving: the planes' offsets and velocities of this step (PlaneMotions); else fixed planes
template <bool kMoving>
double wallLoop(const Model& model, State& state, Workspace& work, const PlaneMotions* motion) {
  const WallList& wl = work.walls;
  const bool history = model.tangentialHistory;
  const double dt = model.particleTimeStep;
  double maxRatio = work.maxOverlapRatio;
  for (size_t k = 0; k < wl.particle.size(); ++k) {
    const int i = wl.particle[k];
    const int p = wl.plane[k];
    const Plane& pl = model.planes[p];
    const double ri = state.radius[i];
    const double gap = dot(pl.normal, state.position[i]) - (kMoving ? motion->offset[p] : pl.offset);
    Vec3 none{};
    Vec3& xi = history ? work.walls.history[k] : none;
    if (gap >= ri) {
      if (history) xi = {};
      continue;
    }
    // the wall is body b: infinite radius and mass (eq. 2.10), at rest in the particle frame or
    // moving with its own velocity (the contact law takes the relative velocity)
    const Vec3 n = -pl.normal;
    const double overlap = ri - gap;
    maxRatio = std::max(maxRatio, overlap / (2 * ri));
    Vec3 vRel = state.velocity[i] + cross(ri * state.angularVelocity[i], n);
    if (kMoving) vRel -= motion->velocity[p];
    const ContactResult c = contactLaw(model.wallPairs[state.species[i]], n, overlap, vRel, wl.sqrtMass[k], xi, dt,
                                       history);
    state.force[i] += c.force;
    work.planeForce[p] -= c.force;
    if (history) state.torque[i] += ri * cross(n, c.force);
  }
  return maxRatio;
}

}  // namespace

void addWallForces(const Model& model, State& state, Workspace& work) {
  work.planeForce.assign(model.planes.size(), Vec3{});
  if (model.movingPlanes) {
    planeMotionsAt(model, state.time, work.planeMotion);  // once per step, not per contact
    work.maxOverlapRatio = wallLoop<true>(model, state, work, &work.planeMotion);
  } else {
    work.maxOverlapRatio = wallLoop<false>(model, state, work, nullptr);
  }
}

}  // namespace vibrobed::sim
