// Walls (eq. 2.10): glued rough-wall particles fixed to the box (thesis ch. 3), extra planes, and
// open faces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/dem/forces.h"
#include "support/fixture.h"

using namespace vibrobed;

TEST(Walls, GluedParticlesStayFixedAndConfineTheBed) {
  sim::Compiled c = test::compileInline(R"(
[box]
size = [0.03, 0.0075, 0.04]
[box.rough_walls]
faces = ["x-", "x+"]
species = "blue"
[[species]]
name = "red"
density = 2525
radius = 1.2365e-3
count = 300
[[species]]
name = "blue"
density = 2525
radius = 1.172e-3
count = 0
[contact]
normal_stiffness = 20000
[vibration]
frequency = 30
amplitude = 2.5e-3
)");
  int glued = 0;
  for (int i = 0; i < c.state.nParticles; ++i) glued += c.state.invMass[i] == 0;
  // 3 columns of 2 radius spacing across the 7.5 mm depth, rows up the 40 mm height, two faces
  const int columns = static_cast<int>(0.0075 / (2 * 1.172e-3)), rows = static_cast<int>((0.04 - 1.172e-3) / (2 * 1.172e-3)) + 1;
  std::printf("glued beads: %d (columns %d x rows %d x 2 faces), mobile %d\n", glued, columns, rows, c.state.nParticles - glued);
  EXPECT_EQ(glued, 2 * columns * rows);
  sim::State start = c.state;
  sim::Workspace work;
  sim::prepareWorkspace(c.model, c.state, work, 1);
  while (c.state.time < 0.2) sim::step(c.model, c.state, work);
  double minX = 1, maxX = 0;
  for (int i = 0; i < c.state.nParticles; ++i) {
    const int i0 = test::indexOf(start, c.state.id[i]);
    if (c.state.invMass[i] == 0) {
      EXPECT_EQ(sim::norm(c.state.position[i] - start.position[i0]), 0.0);  // fixed in the box frame
    } else {
      minX = std::min(minX, c.state.position[i].x - c.state.radius[i]);
      maxX = std::max(maxX, c.state.position[i].x + c.state.radius[i]);
    }
  }
  std::printf("mobile particles span x = [%.4g, %.4g] m inside the glued layers [%.4g, %.4g]\n", minX, maxX,
              2 * 1.172e-3, 0.03 - 2 * 1.172e-3);
  // the beads protrude one diameter; mobile spheres may nest between them but never reach the wall
  EXPECT_GT(minX, 1.172e-3);
  EXPECT_LT(maxX, 0.03 - 1.172e-3);
}

TEST(Walls, ExtraPlaneAndOpenTop) {
  // an inclined plane across the box floor; open top
  sim::Compiled c = test::compileInline(R"(
[box]
size = [0.01, 0.01, 0.02]
walls = ["x-", "x+", "y-", "y+", "z-"]
[[box.plane]]
point = [0.0, 0.0, 0.002]
normal = [0.1, 0.0, 1.0]
[[species]]
name = "glass"
radius = 5e-4
count = 0
[contact]
normal_stiffness = 2000
friction = 0
restitution_normal = 0.5
)");
  test::addParticle(c, {0.005, 0.005, 0.008}, {0, 0, 0}, 5e-4);
  sim::Workspace work;
  sim::prepareWorkspace(c.model, c.state, work, 1);
  while (c.state.time < 1.0) sim::step(c.model, c.state, work);
  const sim::Vec3 x = c.state.position[0];
  const sim::Plane& p = c.model.planes.back();
  const double gap = sim::dot(p.normal, x) - p.offset;
  std::printf("sphere on the inclined plane: rolled to x = %.4g m, gap to the plane %.4g m (radius 5e-4)\n", x.x, gap);
  EXPECT_NEAR(gap, 5e-4, 1e-5);  // resting on the plane, not on the floor below it
  EXPECT_GT(x.x, 0.009);  // z >= 0.002 - 0.1 x descends towards x+: slid down to that wall
}

TEST(Walls, TwoThreadWallPassMatchesOneThread) {
  // a one-layer-deep box: every particle is at the front or back wall, so the wall list is long
  // enough to be split over the threads. Each particle's wall force is summed by one thread in list
  // order: bit-identical to one thread; the plane forces differ only by the order of their sums.
  sim::Compiled c = test::compileInline(R"(
[box]
size = [4e-3, 0.12e-3, 18e-3]
[[species]]
name = "glass"
density = 2525
radius = 55e-6
count = 4400
[contact]
friction = 0.3
[vibration]
frequency = 55
amplitude = 0.9e-3
)");
  // every particle pressed slightly into the front or the back wall, sliding along it
  sim::State s1 = c.state;
  const double depth = c.model.box.size.y;
  for (int i = 0; i < s1.nParticles; ++i) {
    const double r = s1.radius[i];
    s1.position[i].y = i % 3 ? r - 1e-6 : depth - r + 1e-6;
    s1.velocity[i] = {1e-3 * std::sin(i), 1e-4 * std::cos(i), 1e-3 * std::cos(0.7 * i)};
    s1.angularVelocity[i] = {10.0 * std::cos(1.3 * i), 0, 10.0 * std::sin(0.3 * i)};
  }
  sim::State s2 = s1;
  sim::Workspace one, two;
  sim::prepareWorkspace(c.model, s1, one, 1);
  sim::prepareWorkspace(c.model, s2, two, 2);
  ASSERT_EQ(two.nThreads, 2);
  ASSERT_GE(two.walls.particle.size(), 4096u);
  for (int pass = 0; pass < 2; ++pass) {  // the second pass turns the springs the first one made
    for (sim::State* s : {&s1, &s2}) {
      std::fill(s->force.begin(), s->force.end(), sim::Vec3{});
      std::fill(s->torque.begin(), s->torque.end(), sim::Vec3{});
    }
    one.maxOverlapRatio = two.maxOverlapRatio = 0;
    sim::addWallForces(c.model, s1, one);
    sim::addWallForces(c.model, s2, two);
  }
  int differ = 0, touching = 0;
  for (int i = 0; i < s1.nParticles; ++i) {
    differ += s1.force[i].x != s2.force[i].x || s1.force[i].y != s2.force[i].y || s1.force[i].z != s2.force[i].z ||
              s1.torque[i].x != s2.torque[i].x || s1.torque[i].y != s2.torque[i].y || s1.torque[i].z != s2.torque[i].z;
    touching += sim::norm2(s1.force[i]) > 0;
  }
  double planeDiff = 0, planeMax = 0;
  for (size_t p = 0; p < one.planeForce.size(); ++p) {
    planeDiff = std::max(planeDiff, sim::norm(one.planeForce[p] - two.planeForce[p]));
    planeMax = std::max(planeMax, sim::norm(one.planeForce[p]));
  }
  std::printf("wall pass: %zu entries, %d particles touching a wall, %d differ between 1 and 2 threads; "
              "plane forces up to %.4g N, largest difference %.3g N; max overlap %.4g / %.4g d\n",
              two.walls.particle.size(), touching, differ, planeMax, planeDiff, one.maxOverlapRatio, two.maxOverlapRatio);
  EXPECT_GT(touching, 1000);
  EXPECT_EQ(differ, 0);
  EXPECT_LE(planeDiff, 1e-12 * planeMax);
  EXPECT_EQ(one.maxOverlapRatio, two.maxOverlapRatio);
}
