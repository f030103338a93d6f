// Tests of sim/coupling/void_fraction.cpp: eq. 2.14 with exact sphere-slab volume weights.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "sim/coupling/drag.h"
#include "sim/coupling/void_fraction.h"
#include "sim/gas/compile_gas.h"

using namespace vibrobed::sim;

namespace {

Model gasModel(const std::string& toml, const Vec3& box) {
  Model m;
  m.box.size = box;
  const Scene scene = parseScene("[gas]\n" + toml);
  SceneReader reader(scene);
  compileGas(reader, m);
  return m;
}

void addParticle(State& s, const Vec3& x, double r) {
  s.position.push_back(x);
  s.velocity.push_back({});
  s.force.push_back({});
  s.radius.push_back(r);
  s.invMass.push_back(1.0);
  ++s.nParticles;
}

}  // namespace

TEST(VoidFraction, AxisWeightsSumToOneAndSplitAtFaces) {
  const AxisWeights inside = axisWeights(0.5, 0.1, 1.0, 4);
  EXPECT_EQ(inside.count, 1);
  EXPECT_DOUBLE_EQ(inside.w[0], 1.0);
  const AxisWeights straddle = axisWeights(1.0, 0.1, 1.0, 4);  // centred on a face: half each
  ASSERT_EQ(straddle.count, 2);
  EXPECT_NEAR(straddle.w[0], 0.5, 1e-15);
  EXPECT_NEAR(straddle.w[1], 0.5, 1e-15);
  const AxisWeights cap = axisWeights(1.05, 0.1, 1.0, 4);  // cap of height 0.05 below the face
  const double capVolume = M_PI * 0.05 * 0.05 * (3 * 0.1 - 0.05) / 3, sphere = 4.0 / 3.0 * M_PI * 1e-3;
  EXPECT_NEAR(cap.w[0], capVolume / sphere, 1e-14);
  EXPECT_NEAR(cap.w[0] + cap.w[1], 1.0, 1e-15);
  const AxisWeights wall = axisWeights(0.02, 0.1, 1.0, 4);  // part beyond the wall stays in cell 0
  EXPECT_EQ(wall.count, 1);
  EXPECT_DOUBLE_EQ(wall.w[0], 1.0);
}

TEST(VoidFraction, SolidVolumeIsConservedAndLatticeIsExact) {
  // 1 x 1 x 3 cells of 4 mm; simple cubic lattice d = 1 mm with layers centred on z = 2 ... 9 mm,
  // so layers straddle both interior faces (z = 4, 8 mm): the middle cell must see exactly
  // 1 - pi/6, and the solid volume summed over cells equals the particle volume
  Model m = gasModel("cells = [1, 1, 3]\n", {4e-3, 4e-3, 12e-3});
  State s;
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) addParticle(s, {(i + 0.5) * 1e-3, (j + 0.5) * 1e-3, (k + 2.0) * 1e-3}, 0.5e-3);
  initGasState(m, s);
  double solid = 0;
  for (double e : s.gas.voidFraction) solid += (1 - e) * m.gas.cellVolume();
  const double expected = s.nParticles * M_PI / 6 * 1e-9;
  std::printf("solid volume %.15e expected %.15e, middle cell eps %.15f (1 - pi/6 = %.15f)\n", solid, expected,
              s.gas.voidFraction[1], 1 - M_PI / 6);
  EXPECT_NEAR(solid / expected, 1.0, 1e-13);
  EXPECT_NEAR(s.gas.voidFraction[1], 1 - M_PI / 6, 1e-13);
}

TEST(VoidFraction, DisabledGasAllocatesNothing) {
  Model m = gasModel("pressure = 0\n", {4e-3, 4e-3, 4e-3});
  EXPECT_FALSE(m.gas.enabled);
  State s;
  initGasState(m, s);
  EXPECT_TRUE(s.gas.pressure.empty());
  EXPECT_TRUE(s.gas.velocity[2].empty());
}
