// Box motion (eqs. 2.22-2.24) and VALIDATION.md C3: a sphere on a vibrating plate lifts off at
// sin(w t) = 1/Gamma, and never for Gamma < 1.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/vibration.h"
#include "support/fixture.h"

using namespace vibrobed;

TEST(Vibration, BoxMotionIsEq222) {
  sim::Vibration v{9e-4, 55, 0};
  const double w = 2 * M_PI * 55;
  for (double t : {0.0, 1e-3, 7.3e-3}) {
    const sim::BoxMotion m = sim::boxMotionAt(v, t);
    EXPECT_DOUBLE_EQ(m.z, 9e-4 * (1 + std::sin(w * t)));
    EXPECT_DOUBLE_EQ(m.v, 9e-4 * w * std::cos(w * t));
    EXPECT_DOUBLE_EQ(m.a, -9e-4 * w * w * std::sin(w * t));
  }
  EXPECT_NEAR(v.gamma(9.81), 10.96, 0.01);  // the thesis's Gamma = 11 reference
  const sim::BoxMotion before = sim::boxMotionAt(sim::Vibration{9e-4, 55, 1.0}, 0.5);
  EXPECT_EQ(before.z, 9e-4);
  EXPECT_EQ(before.a, 0);
}

namespace {

// returns the lift-off phase in degrees of the first period (or -1 if it never lifts off)
double liftOffPhase(double gamma, double periods) {
  char buf[1024];
  std::snprintf(buf, sizeof buf, R"(
[box]
size = [1e-3, 1e-3, 4e-3]
[[species]]
name = "glass"
density = 2525
radius = 55e-6
count = 0
[contact]
normal_stiffness = 2000
restitution_normal = 0.5
friction = 0
[vibration]
frequency = 55
gamma = %g
[time]
steps_per_contact = 20
)", gamma);
  sim::Compiled c = test::compileInline(buf);
  const double R = 55e-6;
  const double m = 2525 * 4.0 / 3 * M_PI * R * R * R;
  const double sag = m * 9.81 / 2000;  // static overlap
  test::addParticle(c, {5e-4, 5e-4, R - sag}, {0, 0, 0}, R);
  c.model.vibration.startTime = 0;
  c.state.time = 0;
  sim::Workspace work;
  sim::prepareWorkspace(c.model, c.state, work, 1);
  const double w = c.model.vibration.omega();
  while (c.state.time < periods * 2 * M_PI / w) {
    sim::step(c.model, c.state, work);
    if (c.state.position[0].z >= R) {  // overlap gone: the plate no longer pushes
      return std::fmod(w * c.state.time, 2 * M_PI) * 180 / M_PI;
    }
  }
  return -1;
}

}  // namespace

TEST(Vibration, C3NoLiftOffBelowGammaOne) {
  const double phase = liftOffPhase(0.8, 5);
  std::printf("C3 Gamma = 0.8: lift-off phase %s\n", phase < 0 ? "never (5 periods)" : std::to_string(phase).c_str());
  EXPECT_LT(phase, 0);
}

TEST(Vibration, C3LiftOffPhase) {
  for (double gamma : {2.0, 5.0}) {
    const double expected = std::asin(1 / gamma) * 180 / M_PI;
    const double phase = liftOffPhase(gamma, 2);
    std::printf("C3 Gamma = %.0f: contact lost at phase %.3f deg, arcsin(1/Gamma) = %.3f deg\n", gamma, phase, expected);
    EXPECT_NEAR(phase, expected, 2.0);
  }
}
