// Many-particle checks of the contact stages: VALIDATION.md C4 (settled bed: force on the bottom =
// weight, overlap < 1 % d) and energy conservation of an elastic frictionless gas (velocity Verlet).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "sim/analysis/bed_stats.h"
#include "support/fixture.h"

using namespace vibrobed;

namespace {

double totalEnergy(const sim::Model& m, const sim::State& s) {
  double e = 0;
  for (int i = 0; i < s.nParticles; ++i) {
    if (s.invMass[i] == 0) continue;
    const double mass = 1 / s.invMass[i];
    e += 0.5 * mass * sim::norm2(s.velocity[i]) + 0.5 * sim::norm2(s.angularVelocity[i]) / s.invInertia[i];
    e -= mass * sim::dot(m.gravity, s.position[i]);
    // elastic energy of the springs that are compressed right now (pairs and walls)
    for (int j = i + 1; j < s.nParticles; ++j) {
      const double overlap = s.radius[i] + s.radius[j] - sim::norm(s.position[j] - s.position[i]);
      if (overlap > 0) e += 0.5 * m.pair(0, 0).normalStiffness * overlap * overlap;
    }
    for (const sim::Plane& p : m.planes) {
      const double overlap = s.radius[i] - (sim::dot(p.normal, s.position[i]) - p.offset);
      if (overlap > 0) e += 0.5 * m.wallPairs[0].normalStiffness * overlap * overlap;
    }
  }
  return e;
}

}  // namespace

TEST(Contacts, C4SettledBedWeightOnBottom) {
  for (const char* which : {"glass r = 55 um, k_n = 20", "glass d = 2.473 mm, k_n = 20000"}) {
    const bool small = which[10] == '5';
    char buf[1024];
    std::snprintf(buf, sizeof buf, R"(
[box]
size = [%g, %g, %g]
[[species]]
name = "glass"
density = 2525
radius = %g
radius_sigma = %g
count = 1500
[contact]
normal_stiffness = %g
restitution_normal = 0.3
friction = 0
)", small ? 1.65e-3 : 0.037, small ? 0.65e-3 : 0.015, small ? 4e-3 : 0.09, small ? 55e-6 : 1.2365e-3,
                  small ? 7.5e-6 : 0.0, small ? 20.0 : 20000.0);
    sim::Compiled c = test::compileInline(buf);
    sim::Workspace work;
    sim::prepareWorkspace(c.model, c.state, work, 2);
    double weight = 0;
    for (int i = 0; i < c.state.nParticles; ++i) weight += 9.81 / c.state.invMass[i];
    const double settle = small ? 0.05 : 0.4, average = small ? 0.02 : 0.1;
    while (c.state.time < settle) sim::step(c.model, c.state, work);
    double sum = 0, maxOverlap = 0;
    long n = 0;
    while (c.state.time < settle + average) {
      sim::step(c.model, c.state, work);
      sum += -work.planeForce[4].z;  // z- is the fifth box face
      maxOverlap = std::max(maxOverlap, work.maxOverlapRatio);
      ++n;
    }
    const double bottom = sum / n;
    std::printf("C4 %s: <F_bottom> = %.6e N, weight = %.6e N, ratio - 1 = %.2e; max overlap = %.3e d\n", which,
                bottom, weight, bottom / weight - 1, maxOverlap);
    EXPECT_NEAR(bottom / weight, 1.0, 5e-3);
    EXPECT_LT(maxOverlap, 0.01);
  }
}

TEST(Contacts, ElasticFrictionlessGasConservesEnergyVerlet) {
  sim::Compiled c = test::compileInline(R"(
[box]
size = [2e-3, 2e-3, 2e-3]
[[species]]
name = "glass"
density = 2525
radius = 55e-6
count = 300
[contact]
normal_stiffness = 20
restitution_normal = 1.0
friction = 0
[physics]
gravity = 0
[time]
integrator = "verlet"
steps_per_contact = 20
[packing]
candidates = 1
)");
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0, 0.05);
  for (int i = 0; i < c.state.nParticles; ++i) c.state.velocity[i] = {g(rng), g(rng), g(rng)};
  sim::Workspace work;
  sim::prepareWorkspace(c.model, c.state, work, 2);
  const double e0 = totalEnergy(c.model, c.state);
  double worst = 0;
  for (int k = 0; k < 100000; ++k) {
    sim::step(c.model, c.state, work);
    if (k % 1000 == 999) worst = std::max(worst, std::fabs(totalEnergy(c.model, c.state) / e0 - 1));
  }
  std::printf("elastic gas, 300 particles, K_N = 20, 1e5 velocity-Verlet steps: max |E/E0 - 1| = %.3e (target 1e-3), "
              "%lld neighbor builds\n", worst, work.neighbors.builds);
  EXPECT_LT(worst, 1e-3);
}
