// Walls (eq. 2.10): glued rough-wall particles fixed to the box (thesis ch. 3), extra planes, and
// open faces.
#include <gtest/gtest.h>

#include <cstdio>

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
