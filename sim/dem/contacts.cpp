// Particle-particle contacts (thesis eqs. 2.2-2.9) and wall contacts (eq. 2.10), one contact law.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include <omp.h>

#include "sim/dem/contact_law.h"
#include "sim/dem/contacts_wide.h"
#include "sim/dem/forces.h"
#include "sim/dem/integrate.h"
#include "sim/dem/integrate_wide.h"
#include "sim/particle_frame.h"

namespace vibrobed::sim {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "the AVX-512 pass reads Vec3 arrays as rows of three doubles");

bool wideContactsAvailable() {
  const char* simd = std::getenv("VIBROBED_SIMD");  // "sse2": keep the two-lane pass (A/B runs)
  if (simd && std::string(simd) == "sse2") return false;
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
}

void clearForcesAddBody(const Model& model, State& state, const Workspace& work) {
  const BoxMotion frame = particleFrameAt(model, state.time);
  const Vec3 g = model.gravity - Vec3{0, 0, frame.a};  // particle frame: g - a_box(t), eq. 2.1 (g when the bottom is fixed)
  const int n = state.nParticles;
  if (work.wideContacts) {  // eight particles at a time (sim/dem/integrate_wide.h)
    const double gc[3] = {g.x, g.y, g.z};
#pragma omp parallel num_threads(work.nThreads)
    {
      const ParticleRange range = staticRange(n, omp_get_thread_num(), omp_get_num_threads());
      bodyForcesAvx512(&state.force[0].x, &state.torque[0].x, state.invMass.data(), gc, range.begin, range.end);
    }
    return;
  }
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

bool samePairParameters(const PairParameters& a, const PairParameters& b) {
  return a.normalStiffness == b.normalStiffness && a.tangentialStiffness == b.tangentialStiffness &&
         a.normalDamping == b.normalDamping && a.tangentialDamping == b.tangentialDamping && a.friction == b.friction &&
         a.negativeTangentialCompliance == b.negativeTangentialCompliance;
}

// Two passes over thread t's owners. The first finds the touching entries of the list without a
// branch on the touching test (in a packed bed about half the entries touch, in no pattern the
// branch predictor can learn); the second applies the contact law to those only, in list order, so
// every force sum runs in the same order as a single loop over the list would. With AVX-512 both
// passes run eight at a time (sim/dem/contacts_wide.h), pass 1 over the entries of all owners.
// kOnePair: every pair of species has the same parameters (one species, or identical ones), so they
// are not looked up per contact
template <bool kHistory, bool kOnePair>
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
  std::uint8_t* touched = kHistory ? work.neighbors.touched.data() : nullptr;
  const double dt = model.particleTimeStep;
  const int nS = model.nSpecies;
  const int iBegin = nl.threadBegin[t], iEnd = nl.threadBegin[t + 1];

  ContactScratch& cs = work.contactScratch[t];
  const size_t nEntries = static_cast<size_t>(nl.start[iEnd] - nl.start[iBegin]);
  if (cs.entry.size() < nEntries + 16) {  // the AVX-512 pass stores sixteen at a time
    cs.entry.resize(nEntries + 16);
    cs.owner.resize(nEntries + 16);
  }
  std::int32_t* entry = cs.entry.data();
  std::int32_t* owner = cs.owner.data();
  int nTouch = 0;
  if (work.wideContacts) {
    TouchPassArrays a;
    a.position = reinterpret_cast<const double*>(pos);
    a.partner = partner;
    a.owner = nl.owner.data();
    a.touchDistance2 = nl.touchDistance2.data();
    a.touched = touched;
    a.history = kHistory ? reinterpret_cast<double*>(hist) : nullptr;
    a.begin = nl.start[iBegin];
    a.end = nl.start[iEnd];
    a.entry = entry;
    a.ownerOut = owner;
    nTouch = touchPassAvx512(a);
  } else {
    for (int i = iBegin; i < iEnd; ++i) {
      const Vec3 pi = pos[i];
      const double ri = rad[i];
      for (int k = nl.start[i]; k < nl.start[i + 1]; ++k) {
        const int j = partner[k];
        const double sum = ri + rad[j];
        const bool touch = norm2(pos[j] - pi) < sum * sum;
        entry[nTouch] = k;
        owner[nTouch] = i;
        nTouch += touch;
        if (kHistory) {
          const std::uint8_t was = touched[k];
          touched[k] = touch;
          if (was > touch) hist[k] = {};  // contact broken: spring released (rare: the branch predicts well)
        }
      }
    }
  }

  if (work.wideContacts) {  // pass 2 eight contacts at a time, bit-identical (sim/dem/contacts_wide.h)
    PairPassArrays a;
    a.position = reinterpret_cast<const double*>(pos);
    a.velocity = reinterpret_cast<const double*>(vel);
    a.angularVelocity = reinterpret_cast<const double*>(omega);
    a.radius = rad;
    a.species = sp;
    a.partner = partner;
    a.sqrtReducedMass = sqrtMeff;
    a.history = kHistory ? reinterpret_cast<double*>(hist) : nullptr;
    a.entry = entry;
    a.owner = owner;
    a.nTouch = nTouch;
    a.dt = dt;
    a.nSpecies = nS;
    a.pairs = model.pairs.data();
    a.onePair = kOnePair;
    a.force = reinterpret_cast<double*>(force);
    a.torque = reinterpret_cast<double*>(torque);
    return pairPassAvx512(a);
  }

  // pass 2: the contact law, two contacts at a time (sim/dem/contact_law.h); the forces are then
  // summed contact by contact in list order
  using lanes::Vd;
  using lanes::V3;
  Vd maxOverlap = {0, 0}, maxDiameter = {1, 1};
  const auto lanePair = [](const PairParameters& p0, const PairParameters& p1) {
    return LawParameters<Vd>{{p0.normalStiffness, p1.normalStiffness},
                             {p0.tangentialStiffness, p1.tangentialStiffness},
                             {p0.normalDamping, p1.normalDamping},
                             {p0.tangentialDamping, p1.tangentialDamping},
                             {p0.friction, p1.friction},
                             {p0.negativeTangentialCompliance, p1.negativeTangentialCompliance}};
  };
  const LawParameters<Vd> onePair = lanePair(model.pairs[0], model.pairs[0]);
  int i = -1;
  Vec3 fi{}, ti{};
  const auto flushOwner = [&] {
    if (i >= 0) {
      force[i] += fi;
      torque[i] += ti;
    }
  };
  for (int c = 0; c < nTouch; c += 2) {
    const int c1 = std::min(c + 1, nTouch - 1);  // an odd last contact fills both lanes
    const int i0 = owner[c], i1 = owner[c1];
    const int k0 = entry[c], k1 = entry[c1];
    const int j0 = partner[k0], j1 = partner[k1];
    const auto lane = [](const Vec3& a, const Vec3& b) { return V3{Vd{a.x, b.x}, Vd{a.y, b.y}, Vd{a.z, b.z}}; };
    const V3 d = lane(pos[j0], pos[j1]) - lane(pos[i0], pos[i1]);
    const Vd ri = {rad[i0], rad[i1]}, rj = {rad[j0], rad[j1]};
    const Vd sum = ri + rj;
    const Vd dist = squareRoot(norm2(d));
    const V3 n = (1.0 / dist) * d;  // eq. 2.3
    const Vd overlap = sum - dist;
    // the largest overlap / d so far, compared without dividing: a/b > c/e <=> a e > c b (b, e > 0)
    const Vd diameter = 2.0 * select(rj < ri, rj, ri);
    const auto larger = overlap * maxDiameter > maxOverlap * diameter;
    maxOverlap = select(larger, overlap, maxOverlap);
    maxDiameter = select(larger, diameter, maxDiameter);
    // contact-point velocity of i relative to j
    const V3 vRel = lane(vel[i0], vel[i1]) - lane(vel[j0], vel[j1]) +
                    cross(ri * lane(omega[i0], omega[i1]) + rj * lane(omega[j0], omega[j1]), n);
    const LawParameters<Vd> p = kOnePair ? onePair : lanePair(model.pairs[sp[i0] * nS + sp[j0]], model.pairs[sp[i1] * nS + sp[j1]]);
    const Vd sqrtM = {sqrtMeff[k0], sqrtMeff[k1]};
    V3 xi{};
    if (kHistory) xi = lane(hist[k0], hist[k1]);
    const V3 f = contactLawT<kHistory>(p, n, overlap, vRel, sqrtM, xi, dt);
    const V3 arm = cross(n, f);  // torques R_i n x F and R_j n x F
    const int nLanes = c1 > c ? 2 : 1;
    for (int l = 0; l < nLanes; ++l) {
      const int il = l ? i1 : i0, jl = l ? j1 : j0;
      if (il != i) {
        flushOwner();
        i = il;
        fi = {};
        ti = {};
      }
      const Vec3 fl{f.x[l], f.y[l], f.z[l]};
      fi += fl;
      force[jl] -= fl;
      if (kHistory) {
        const Vec3 al{arm.x[l], arm.y[l], arm.z[l]};
        hist[l ? k1 : k0] = {xi.x[l], xi.y[l], xi.z[l]};
        ti += ri[l] * al;
        torque[jl] += rj[l] * al;
      }
    }
  }
  flushOwner();
  return std::max(maxOverlap[0] / maxDiameter[0], maxOverlap[1] / maxDiameter[1]);
}

}  // namespace

void addContactForces(const Model& model, State& state, Workspace& work) {
  const int nThreads = work.nThreads;
  const int n = state.nParticles;
  if (static_cast<int>(work.threadForce.size()) != nThreads) {
    work.threadForce.assign(nThreads, {});
    work.threadTorque.assign(nThreads, {});
  }
  if (static_cast<int>(work.contactScratch.size()) != nThreads) work.contactScratch.assign(nThreads, {});
  std::vector<double>& ratio = work.threadRatio;
  ratio.assign(nThreads, 0.0);  // no allocation after the first step
  bool onePair = true;
  for (const PairParameters& p : model.pairs) onePair = onePair && samePairParameters(p, model.pairs[0]);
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
    const bool history = model.tangentialHistory;
    ratio[t] = onePair ? (history ? contactLoop<true, true>(model, state, work, t, force, torque)
                                  : contactLoop<false, true>(model, state, work, t, force, torque))
                       : (history ? contactLoop<true, false>(model, state, work, t, force, torque)
                                  : contactLoop<false, false>(model, state, work, t, force, torque));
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

// kMoving: the planes' offsets and velocities of this step (PlaneMotions); else fixed planes.
// Entries [begin, end) of the wall list, a whole number of particles; their forces on the planes
// go to planeForce. Two passes as for the pairs: the touching entries first, without a branch,
// then the law.
template <bool kMoving>
double wallLoop(const Model& model, State& state, Workspace& work, const PlaneMotions* motion, size_t begin, size_t end,
                Vec3* planeForce) {
  WallList& wl = work.walls;
  const bool history = model.tangentialHistory;
  const double dt = model.particleTimeStep;
  const Vec3* pos = state.position.data();
  const double* rad = state.radius.data();
  if (work.wideContacts) {  // both passes eight at a time (sim/dem/contacts_wide.h)
    WallPassArrays a;
    a.position = &pos[0].x;
    a.velocity = &state.velocity[0].x;
    a.angularVelocity = &state.angularVelocity[0].x;
    a.radius = rad;
    a.species = state.species.data();
    a.particle = wl.particle.data();
    a.plane = wl.plane.data();
    a.sqrtMass = wl.sqrtMass.data();
    a.touched = history ? wl.touched.data() : nullptr;
    a.history = history ? &wl.history[0].x : nullptr;
    a.touching = wl.touching.data() + begin;
    a.begin = static_cast<int>(begin);
    a.end = static_cast<int>(end);
    a.planes = work.wallPlanes.data();
    a.moving = kMoving;
    a.wallPairs = model.wallPairs.data();
    a.onePair = std::all_of(model.wallPairs.begin(), model.wallPairs.end(),
                            [&](const PairParameters& p) { return samePairParameters(p, model.wallPairs[0]); });
    a.dt = dt;
    a.force = &state.force[0].x;
    a.torque = &state.torque[0].x;
    a.planeForce = &planeForce[0].x;
    return wallPassAvx512(a);
  }
  const auto gapOf = [&](int i, int p) {
    return dot(model.planes[p].normal, pos[i]) - (kMoving ? motion->offset[p] : model.planes[p].offset);
  };
  std::int32_t* touching = wl.touching.data() + begin;
  int nTouch = 0;
  for (size_t k = begin; k < end; ++k) {
    const bool touch = gapOf(wl.particle[k], wl.plane[k]) < rad[wl.particle[k]];
    touching[nTouch] = static_cast<std::int32_t>(k);
    nTouch += touch;
    if (history) {
      const std::uint8_t was = wl.touched[k];
      wl.touched[k] = touch;
      if (was > touch) wl.history[k] = {};  // contact broken: spring released
    }
  }
  double maxRatio = 0;
  for (int c = 0; c < nTouch; ++c) {
    const int k = touching[c];
    const int i = wl.particle[k];
    const int p = wl.plane[k];
    const double ri = rad[i];
    // the wall is body b: infinite radius and mass (eq. 2.10), at rest in the particle frame or
    // moving with its own velocity (the contact law takes the relative velocity)
    const Vec3 n = -model.planes[p].normal;
    const double overlap = ri - gapOf(i, p);
    maxRatio = std::max(maxRatio, overlap / (2 * ri));
    Vec3 vRel = state.velocity[i] + cross(ri * state.angularVelocity[i], n);
    if (kMoving) vRel -= motion->velocity[p];
    Vec3 none{};
    Vec3& xi = history ? wl.history[k] : none;
    const Vec3 f = contactLaw(model.wallPairs[state.species[i]], n, overlap, vRel, wl.sqrtMass[k], xi, dt, history);
    state.force[i] += f;
    planeForce[p] -= f;
    if (history) state.torque[i] += ri * cross(n, f);
  }
  return maxRatio;
}

}  // namespace

void addWallForces(const Model& model, State& state, Workspace& work) {
  const size_t nPlanes = model.planes.size(), nEntries = work.walls.particle.size();
  work.planeForce.assign(nPlanes, Vec3{});
  if (work.walls.touching.size() < nEntries) work.walls.touching.resize(nEntries);
  const PlaneMotions* motion = nullptr;
  if (model.movingPlanes) {
    planeMotionsAt(model, state.time, work.planeMotion);  // once per step, not per contact
    motion = &work.planeMotion;
  }
  if (work.wideContacts) {  // the planes as the AVX-512 wall pass reads them
    work.wallPlanes.assign(kWallPlaneStride * nPlanes, 0.0);
    for (size_t p = 0; p < nPlanes; ++p) {
      double* q = &work.wallPlanes[kWallPlaneStride * p];
      const Vec3 n = model.planes[p].normal, v = motion ? motion->velocity[p] : Vec3{};
      q[0] = n.x, q[1] = n.y, q[2] = n.z, q[3] = motion ? motion->offset[p] : model.planes[p].offset;
      q[4] = v.x, q[5] = v.y, q[6] = v.z;
    }
  }
  const auto loop = [&](size_t begin, size_t end, Vec3* planeForce) {
    return model.movingPlanes ? wallLoop<true>(model, state, work, motion, begin, end, planeForce)
                              : wallLoop<false>(model, state, work, motion, begin, end, planeForce);
  };
  // a short list is not worth waking the other threads for
  const int nThreads = nEntries >= 2048 ? work.nThreads : 1;
  double maxRatio = 0;
  if (nThreads == 1) {
    maxRatio = loop(0, nEntries, work.planeForce.data());
  } else {
    // each thread takes a run of whole particles (the list is sorted by particle), so no two
    // threads touch one particle; the plane forces are summed in thread order (reproducible)
    const size_t row = (nPlanes + 7) / 8 * 8;  // rows of whole cache lines: no false sharing
    work.threadPlaneForce.assign(row * nThreads, Vec3{});
    std::vector<double>& ratio = work.threadRatio;
    ratio.assign(nThreads, 0.0);
    const std::int32_t* particle = work.walls.particle.data();
#pragma omp parallel num_threads(nThreads)
    {
      const int t = omp_get_thread_num();
      const auto boundary = [&](int s) {
        size_t k = nEntries * s / nThreads;
        while (k > 0 && k < nEntries && particle[k] == particle[k - 1]) ++k;
        return k;
      };
      ratio[t] = loop(boundary(t), boundary(t + 1), work.threadPlaneForce.data() + row * t);
    }
    for (int t = 0; t < nThreads; ++t)
      for (size_t p = 0; p < nPlanes; ++p) work.planeForce[p] += work.threadPlaneForce[row * t + p];
    maxRatio = *std::max_element(ratio.begin(), ratio.end());
  }
  work.maxOverlapRatio = std::max(work.maxOverlapRatio, maxRatio);
}

}  // namespace vibrobed::sim
