// The intruder (sim/dem/intruder.cpp, thesis ch. 6): its partner list through the cell grid finds
// exactly the contacts a brute-force search finds, it is in no other list, the gas ignores it,
// and it is held, released and guided as the scene says.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "sim/coupling/void_fraction.h"
#include "sim/dem/intruder.h"
#include "support/fixture.h"

namespace vibrobed::sim {
namespace {

const char* kImpact = R"(
[box]
size = [0.03, 0.004, 0.05]
[[species]]
name = "beads"
density = 1000
radius = 0.5e-3
radius_sigma = 0.05e-3
count = 1500
[intruder]
radius = 3.75e-3
density = 1400
position = [0.015, 0.002, 0.045]
velocity = [0.0, 0.0, -2.0]
surface_gap = 0.0
[contact]
normal_stiffness = 20000.0
wall_friction = 0.0
[gas]
pressure = 101325
cells = [20, 1, 33]
[packing]
settle_time = 0.01
)";

// contacts (overlapping pairs) of particle I according to a list of candidate partners
std::vector<int> contactsFrom(const State& s, int I, const std::vector<std::int32_t>& candidates) {
  std::vector<int> out;
  for (int j : candidates)
    if (norm(s.position[j] - s.position[I]) < s.radius[I] + s.radius[j]) out.push_back(j);
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Intruder, PartnerListMatchesBruteForceDuringImpact) {
  Compiled c = test::compileInline(kImpact);
  const Model& m = c.model;
  ASSERT_TRUE(m.intruder.enabled);
  Workspace work;
  prepareWorkspace(m, c.state, work, 1);
  ASSERT_GE(work.intruder.index, 0);
  int checks = 0, contactChecks = 0, maxContacts = 0;
  const long long stepsTotal = static_cast<long long>((0.01 + 0.02) / m.particleTimeStep / m.particleStepsPerGasStep);
  for (long long k = 0; k < stepsTotal; ++k) {
    step(m, c.state, work);
    if (k % 25 != 0 || c.state.time < 0) continue;
    const int I = work.intruder.index;
    ASSERT_EQ(c.state.species[I], m.intruder.species) << "the intruder index follows the re-sorts";
    // the list holds everything within the reach at the build; the contacts now are exactly those of brute force
    const std::vector<int> fromList = contactsFrom(c.state, I, work.intruder.partner);
    const std::vector<int> brute = contactsFrom(c.state, I, intruderPartnersBruteForce(c.state, I, 0.0));
    ASSERT_EQ(fromList, brute) << "t = " << c.state.time;
    maxContacts = std::max(maxContacts, int(brute.size()));
    contactChecks += !brute.empty();
    ++checks;
    // and nobody else lists the intruder
    const NeighborList& nl = work.neighbors;
    for (int i = 0; i + 1 < int(nl.start.size()); ++i)
      for (int e = nl.start[i]; e < nl.start[i + 1]; ++e) ASSERT_TRUE(i != I && nl.partner[e] != I);
  }
  std::printf("intruder list vs brute force: %d checks (%d with contacts, up to %d contacts), %lld intruder list builds, %lld pair list builds\n",
              checks, contactChecks, maxContacts, work.intruder.builds, work.neighbors.builds);
  EXPECT_GT(contactChecks, 5);
  EXPECT_GT(maxContacts, 5);
}

TEST(Intruder, FreshListEqualsBruteForceWithinReach) {
  Compiled c = test::compileInline(kImpact);
  const Model& m = c.model;
  // put the intruder into the bed among the particles and build
  const int I = findIntruder(m, c.state);
  c.state.position[I] = {0.015, 0.002, 0.006};
  Workspace work;
  prepareWorkspace(m, c.state, work, 1);
  std::vector<std::int32_t> list = work.intruder.partner;
  std::vector<std::int32_t> brute = intruderPartnersBruteForce(c.state, work.intruder.index, work.intruder.reach);
  std::sort(list.begin(), list.end());
  EXPECT_EQ(list, brute);
  EXPECT_GT(brute.size(), 20u);
  std::printf("fresh intruder list: %zu partners within R + r + %.3g m, brute force %zu\n", list.size(),
              work.intruder.reach, brute.size());
}

TEST(Intruder, HeldUntilReleaseThenGuidedAndNotCoupledToGas) {
  Compiled c = test::compileInline(kImpact);
  const Model& m = c.model;
  Workspace work;
  prepareWorkspace(m, c.state, work, 1);
  // settling (t < 0): held at its position
  while (c.state.time < -0.5 * m.gasTimeStep) step(m, c.state, work);
  int I = work.intruder.index;
  EXPECT_NEAR(c.state.position[I].z, 0.045, 1e-12);
  EXPECT_FALSE(c.state.intruderReleased);
  step(m, c.state, work);
  I = work.intruder.index;
  EXPECT_TRUE(c.state.intruderReleased);
  EXPECT_NEAR(c.state.velocity[I].z, -2.0, 0.05);
  for (int k = 0; k < 200; ++k) step(m, c.state, work);
  I = work.intruder.index;
  EXPECT_DOUBLE_EQ(c.state.position[I].y, 0.002);  // the guide walls
  EXPECT_DOUBLE_EQ(c.state.velocity[I].y, 0.0);
  // the gas: no weights, no drag
  GasParticleWeights pw;
  computeParticleWeights(m, c.state.position, c.state.radius, c.state.species, c.state.nParticles, pw);
  EXPECT_EQ(pw.start[I], pw.start[I + 1]);
  EXPECT_EQ(c.state.gas.dragCoefficient[I], 0.0);
  EXPECT_GT(pw.start[I == 0 ? 2 : 1] - pw.start[I == 0 ? 1 : 0], 0);
}

// the same bed (8 mm deep, so that the sphere fits without guides): no large sphere | the sphere as
// an [intruder] | the sphere as an ordinary species (one cell size and skin from its radius);
// particle-steps/s measured interleaved in one process
TEST(Intruder, OwnListKeepsTheBedFast) {
  const std::string bed = R"(
[box]
size = [0.03, 0.008, 0.05]
[[species]]
name = "beads"
density = 1000
radius = 0.5e-3
radius_sigma = 0.05e-3
count = 2500
[contact]
normal_stiffness = 20000.0
)";
  const std::string sphere = "radius = 3.75e-3\ndensity = 1400\n";
  Compiled none = test::compileInline(bed);
  Compiled own = test::compileInline(bed + "[intruder]\n" + sphere + "position = [0.015, 0.004, 0.045]\nguided = false\n");
  Compiled plain = test::compileInline(bed + "[[species]]\nname = \"sphere\"\ncount = 0\n" + sphere);
  test::addParticle(plain, {0.015, 0.004, 0.045}, {0, 0, 0}, 3.75e-3, 1);
  Compiled* cases[3] = {&none, &own, &plain};
  const char* names[3] = {"no sphere", "intruder list", "sphere as a species"};
  Workspace work[3];
  for (int c = 0; c < 3; ++c) {
    // the sphere rests on the bed
    const int I = cases[c]->state.nParticles - 1;
    double top = 0;
    for (int i = 0; i < I; ++i) top = std::max(top, cases[c]->state.position[i].z + cases[c]->state.radius[i]);
    if (c > 0) cases[c]->state.position[I] = {0.015, 0.004, top + 3.75e-3 + 1e-5};
    cases[c]->state.intruderReleased = true;  // released where it is, at rest
    prepareWorkspace(cases[c]->model, cases[c]->state, work[c], 1);
  }
  double seconds[3] = {0, 0, 0};
  long long steps[3] = {0, 0, 0};
  for (int round = 0; round < 3; ++round)
    for (int c = 0; c < 3; ++c) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < 300; ++k) step(cases[c]->model, cases[c]->state, work[c]);
      seconds[c] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      steps[c] += 300;
    }
  double rate[3];
  for (int c = 0; c < 3; ++c) {
    rate[c] = double(steps[c]) * cases[c]->state.nParticles / seconds[c];
    std::printf("%-20s %d particles, skin %.3g m, cell %.3g m: %.3g particle-steps/s (1 thread, measured under load)\n", names[c],
                cases[c]->state.nParticles, cases[c]->model.neighborSkin, work[c].cells.cellSize, rate[c]);
  }
  std::printf("intruder list / no sphere %.2f, intruder list / sphere as a species %.2f\n", rate[1] / rate[0], rate[1] / rate[2]);
  EXPECT_GT(rate[1], 1.25 * rate[2]);
  EXPECT_GT(rate[1], 0.6 * rate[0]);
}

}  // namespace
}  // namespace vibrobed::sim
