// C1/C2 impacts (VALIDATION.md §1): a hand-placed pair or sphere-wall contact through step().
#include "sim/verification/head_on.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "sim/dem/packing.h"
#include "sim/scene/compile_scene.h"
#include "sim/step.h"

namespace vibrobed::sim {

namespace {

std::string impactScene(const ImpactSetup& s) {
  char buf[1024];
  std::snprintf(buf, sizeof buf, R"(
[box]
size = [2e-3, 2e-3, 2e-3]
%s
[[species]]
name = "glass"
density = 2525
radius = 55e-6
count = 0
[contact]
normal_stiffness = 20
restitution_normal = 0.97
restitution_tangential = %g
friction = %g
[physics]
gravity = 0
[time]
steps_per_contact = %g
integrator = "%s"
[neighbor]
skin = %g
)", s.wall ? "walls = [\"z-\"]" : "walls = []", s.restitutionTangential, s.friction, s.stepsPerContact,
                s.verlet ? "verlet" : "first-order", 11e-6);
  return buf;
}

int addParticle(Compiled& c, const Vec3& x, const Vec3& v) {
  appendParticle(c.state, x, kImpactRadius, c.model.species[0].density, 0, false);
  c.state.velocity.back() = v;
  return c.state.nParticles - 1;
}

int indexOf(const State& s, int id) {  // memory order changes on re-sorts
  for (int i = 0; i < s.nParticles; ++i)
    if (s.id[i] == id) return i;
  return -1;
}

// contact-point velocity of a relative to b (b = wall when `wall`)
Vec3 contactVelocity(const State& s, int a, int b, const Vec3& n, bool wall) {
  if (wall) return s.velocity[a] + cross(s.radius[a] * s.angularVelocity[a], n);
  return s.velocity[a] - s.velocity[b] + cross(s.radius[a] * s.angularVelocity[a] + s.radius[b] * s.angularVelocity[b], n);
}

}  // namespace

Impact runImpact(const ImpactSetup& setup) {
  Compiled c = compileScene(parseScene(impactScene(setup), "impact.toml"));
  const double R = kImpactRadius, gap = setup.gapFraction * R, vn = setup.normalVelocity, vt = setup.tangentialVelocity;
  const bool wall = setup.wall;
  int a, b = -1;
  const Vec3 n = wall ? Vec3{0, 0, -1} : Vec3{1, 0, 0};  // from a to b
  if (wall) {
    a = addParticle(c, {1e-3, 1e-3, R + gap}, {vt, 0, -vn});
  } else {
    // the tangential motion comes from spin (contact-point velocity R (w_a + w_b) x n = vt y), so the
    // centres do not drift sideways and the normal stays along x
    a = addParticle(c, {1e-3 - R - gap / 2, 1e-3, 1e-3}, {vn / 2, 0, 0});
    b = addParticle(c, {1e-3 + R + gap / 2, 1e-3, 1e-3}, {-vn / 2, 0, 0});
    c.state.angularVelocity[a] = c.state.angularVelocity[b] = {0, 0, vt / (2 * R)};
  }
  Workspace work;
  prepareWorkspace(c.model, c.state, work, 1);
  const Vec3 before = contactVelocity(c.state, a, b, n, wall);
  const Vec3 p0 = (1.0 / c.state.invMass[a]) * c.state.velocity[a];
  const Vec3 w0 = c.state.angularVelocity[a];
  int inContact = 0, steps = 0;
  bool touched = false;
  const int idA = c.state.id[a], idB = wall ? -1 : c.state.id[b];
  const auto t0 = std::chrono::steady_clock::now();
  for (; steps < 100000; ++steps) {
    step(c.model, c.state, work);
    a = indexOf(c.state, idA);
    if (!wall) b = indexOf(c.state, idB);
    const double overlap = wall ? R - c.state.position[a].z : 2 * R - norm(c.state.position[b] - c.state.position[a]);
    if (overlap > 0) ++inContact, touched = true;
    else if (touched) break;
  }
  const double stepSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // after the contact, measure in the final contact frame (friction tilts the pair a little)
  const Vec3 nAfter = wall ? n : (1.0 / norm(c.state.position[b] - c.state.position[a])) * (c.state.position[b] - c.state.position[a]);
  const Vec3 after = contactVelocity(c.state, a, b, nAfter, wall);
  const Vec3 dp = (1.0 / c.state.invMass[a]) * c.state.velocity[a] - p0;
  Impact r;
  r.en = -dot(after, nAfter) / dot(before, n);
  const Vec3 tb = before - dot(before, n) * n, ta = after - dot(after, nAfter) * nAfter;
  r.tangentRatio = norm(tb) > 0 ? dot(ta, tb) / dot(tb, tb) : 0;
  r.dt = c.model.particleTimeStep;
  r.steps = steps + 1;
  r.stepSeconds = stepSeconds;
  r.contactTime = inContact * r.dt;
  r.normalImpulse = std::fabs(dot(dp, n));
  // the tangential impulse from the spin change, I |dw| / R: the torque R n x F sees the
  // instantaneous contact frame, so a slight tilt of the normal during sliding does not enter
  r.tangentialImpulse = norm(c.state.angularVelocity[a] - w0) / (c.state.invInertia[a] * R);
  const double m = 1.0 / c.state.invMass[a];
  r.meff = wall ? m : m / 2;
  return r;
}

double impactContactTime(double meff) { return std::sqrt((M_PI * M_PI + std::pow(std::log(0.97), 2)) / (20.0 / meff)); }

}  // namespace vibrobed::sim
