// The void detector of thesis ch. 6 (sim/analysis/void_collapse.cpp) on constructed beds: a channel
// open to the surface, a channel pinched off at a known height, and the collapse tracker.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/analysis/void_collapse.h"
#include "support/fixture.h"

namespace vibrobed::sim {
namespace {

const char* kBox = R"(
[box]
size = [0.04, 0.004, 0.06]
[[species]]
name = "beads"
radius = 0.5e-3
count = 0
[intruder]
radius = 5e-3
position = [0.02, 0.002, 0.055]
)";

// a simple cubic lattice of beads (spacing d) filling z < top, except the channel |x - 0.02| < halfWidth
// for z in (channelBottom, top), where a plug fills [plugLo, plugHi)
Compiled bed(double top, double halfWidth, double channelBottom, double plugLo, double plugHi) {
  Compiled c = test::compileInline(kBox);
  const double d = 1e-3;
  for (double z = 0.5 * d; z < top; z += d)
    for (double x = 0.5 * d; x < 0.04; x += d)
      for (double y = 0.5 * d; y < 0.004; y += d) {
        const bool inChannel = std::fabs(x - 0.02) < halfWidth && z > channelBottom;
        const bool inPlug = z >= plugLo && z < plugHi;
        if (inChannel && !inPlug) continue;
        test::addParticle(c, {x, y, z}, {0, 0, 0}, 0.5e-3);
      }
  return c;
}

TEST(VoidCollapse, OpenChannelAboveTheIntruder) {
  Compiled c = bed(0.03, 5e-3, 0.012, 1, 1);  // the intruder top at 12 mm, channel open to the 30 mm surface
  const double h = 2e-3;
  const std::vector<double> f = columnSolidsFraction(c.model, c.state, 0.02, 4e-3, h);
  const double bulk = f[2];
  EXPECT_NEAR(bulk, M_PI / 6, 0.06);  // a cubic lattice: pi/6
  const VoidState v = measureVoid(f, h, 0.012, 0.03, 0.5 * bulk);
  EXPECT_TRUE(v.below);
  EXPECT_TRUE(v.open);
  EXPECT_FALSE(v.closed);
  EXPECT_NEAR(v.depth, 0.03 - 0.012, 1e-9);
  std::printf("open channel: bulk solids fraction %.3f, void depth %.4g m\n", bulk, v.depth);
}

TEST(VoidCollapse, PinchedChannelGivesTheLidHeight) {
  Compiled c = bed(0.03, 5e-3, 0.012, 0.020, 0.024);  // walls met between 20 and 24 mm
  const double h = 2e-3;
  const std::vector<double> f = columnSolidsFraction(c.model, c.state, 0.02, 4e-3, h);
  const VoidState v = measureVoid(f, h, 0.012, 0.03, 0.5 * M_PI / 6);
  EXPECT_TRUE(v.closed);
  EXPECT_FALSE(v.open);
  EXPECT_NEAR(v.lidZ, 0.021, 1e-9);  // the centre of the first filled bin [20, 22) mm
  // a plug near the surface (crater rim, splash) is not a collapse
  Compiled top = bed(0.03, 5e-3, 0.012, 0.028, 0.030);
  const VoidState t = measureVoid(columnSolidsFraction(top.model, top.state, 0.02, 4e-3, h), h, 0.012, 0.03, 0.5 * M_PI / 6);
  EXPECT_TRUE(t.open);
  EXPECT_FALSE(t.closed);
  // material resting on the intruder is no void
  Compiled filled = bed(0.03, 5e-3, 0.012, 0.012, 0.030);
  const VoidState u = measureVoid(columnSolidsFraction(filled.model, filled.state, 0.02, 4e-3, h), h, 0.012, 0.03, 0.5 * M_PI / 6);
  EXPECT_FALSE(u.closed);
  std::printf("pinched channel: lid at %.4g m (constructed: 20-24 mm)\n", v.lidZ);
}

TEST(VoidCollapse, TrackerRecordsTheFirstPersistentClosure) {
  const double surface = 0.03, h = 2e-3, R = 5e-3;
  VoidCollapseTracker tr(surface, h);
  // the intruder falls at 1 m/s from touching the surface; the channel closes at 21 mm from t = 20 ms
  for (int k = 0; k <= 30; ++k) {
    const double t = 1e-3 * k, z = surface + R - 1.0 * t;
    VoidState v;
    v.below = z + R < surface;
    v.depth = v.below ? surface - std::ceil((z + R) / h) * h : 0;
    v.open = v.below && k < 20;
    v.closed = k >= 20;
    v.lidZ = 0.021;
    tr.add(t, z, R, v);
  }
  ASSERT_TRUE(tr.collapsed());
  EXPECT_NEAR(tr.impactTime(), 0.0, 1e-12);
  EXPECT_NEAR(tr.collapseDepth(), 0.009, 1e-12);
  EXPECT_NEAR(tr.collapseTime(), 0.020, 1e-12);
  // the centre passed 21 mm at t = (35 - 21) mm / (1 m/s) = 14 ms: t_c,close = 6 ms
  EXPECT_NEAR(tr.closeTime(), 0.006, 1e-9);
}

}  // namespace
}  // namespace vibrobed::sim
