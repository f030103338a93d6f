// Tests sim/guard.cpp: the gas DT limit against the measured onset of the instability, automatic
// steps shortened with a notice, given ones refused with the key and the largest safe value,
// the plate stroke under the lid, the expected overlap against a measured vibrated bed.
#include "sim/guard.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/controls.h"
#include "sim/coupling/drag.h"
#include "sim/coupling/drag_closures.h"
#include "sim/errors.h"
#include "sim/scene/compile_scene.h"
#include "sim/step.h"
#include "support/fixture.h"

namespace vibrobed::sim {
namespace {

// the thesis §2.4.1 column at 0.01 atm with 50 glass beads: 3.3e-4 x 4.0e-4 m cells, 55 Hz, A = 0.9 mm
std::string column(double pressure, const std::string& extraGas, double viscosity = 1.8e-5) {
  return R"(
[box]
size = [2.64e-3, 0.65e-3, 10e-3]
[[species]]
name = "glass"
radius = 55e-6
count = 50
[vibration]
frequency = 55
amplitude = 0.9e-3
[check]
max_overlap = 0.5
[gas]
cells = [8, 1, 25]
pressure = )" + formatNumber(pressure) + "\nviscosity = " + formatNumber(viscosity) + "\n" + extraGas + "\n";
}

bool hasNotice(const std::vector<std::string>& notices, const std::string& part) {
  for (const std::string& n : notices)
    if (n.find(part) != std::string::npos) return true;
  return false;
}

// 3 rho / (8 mu sum 1/h^2) and the advection part with u = 2 A w, by hand
double handGasLimit(double pressure, double viscosity) {
  const double rho = pressure * 28.8e-3 / (kGasConstant * 293.15);
  const double hx = 2.64e-3 / 8, hz = 10e-3 / 25;
  const double viscous = 3 * rho / (8 * viscosity * (1 / (hx * hx) + 1 / (hz * hz)));
  const double u = 2 * 0.9e-3 * 2 * M_PI * 55;
  return 1 / (1 / viscous + u * (1 / hx + 1 / hz));
}

TEST(Guard, GasStepLimitMatchesTheHandFormula) {
  Compiled c = test::compileInline(column(1013.25, ""));
  const StabilityLimits L = stabilityLimits(c.model);
  std::printf("0.01 atm: shear-mode bound %.4e s, viscous DT limit %.4e s, with advection %.4e s (hand %.4e s), "
              "acoustic Courant %.3g\n",
              L.gasShearModeStep, L.gasViscousStep, L.gasStep, handGasLimit(1013.25, 1.8e-5), L.acousticCourant);
  EXPECT_NEAR(L.gasStep, handGasLimit(1013.25, 1.8e-5), 1e-12 * L.gasStep);
  EXPECT_NEAR(L.gasShearModeStep, 2.155e-5, 0.001e-5);  // the measured onset at this pressure
  // at 1 atm the thesis DT = 2.5e-5 s is far inside; the acoustic Courant number is ~22 (p is implicit)
  Compiled air = test::compileInline(column(101325, "time_step = 2.5e-5"));
  const StabilityLimits La = stabilityLimits(air.model);
  std::printf("1 atm: DT limit %.4e s, acoustic Courant %.3g at DT = 2.5e-5 s\n", La.gasStep, La.acousticCourant);
  EXPECT_GT(La.gasStep, 9 * 2.5e-5);
  EXPECT_NEAR(La.acousticCourant, 343.0 / std::sqrt(1.4) * 2.5e-5 / 3.3e-4, 0.5);
}

TEST(Guard, GivenGasStepAboveTheLimitIsRefused) {
  // the thesis (§2.4.1) needed DT = 5e-6 s instead of 2.5e-5 s at 0.01 atm and at 100 x viscosity
  for (const auto& [p, mu] : {std::pair{1013.25, 1.8e-5}, std::pair{101325.0, 1.8e-3}}) {
    try {
      test::compileInline(column(p, "time_step = 2.5e-5", mu));
      FAIL() << "no SceneError at p = " << p << ", mu = " << mu;
    } catch (const SceneError& e) {
      std::printf("%s\n", e.what());
      EXPECT_EQ(e.key, "gas.time_step");
      EXPECT_EQ(e.line, 17);
      EXPECT_EQ(e.allowed, "<= " + formatNumber(handGasLimit(p, mu)) + " s");
    }
  }
  // exactly at the limit: accepted and kept
  const double at = handGasLimit(1013.25, 1.8e-5);
  Compiled c = test::compileInline(column(1013.25, "time_step = " + formatNumber(at)));
  EXPECT_NEAR(c.model.gas.timeStep, at, 1e-5 * at);  // the 6-digit number of the scene
}

TEST(Guard, AutomaticGasStepIsShortenedWithANotice) {
  Compiled c = test::compileInline(column(1013.25, ""));
  const double limit = stabilityLimits(c.model).gasStep;
  EXPECT_NEAR(c.model.gas.timeStep, kAutomaticGasStepShare * limit, 1e-12);
  EXPECT_NEAR(c.model.particleTimeStep * c.model.particleStepsPerGasStep, c.model.gas.timeStep, 1e-15);
  ASSERT_TRUE(hasNotice(c.notices, "gas.time_step: automatic DT shortened"));
  std::printf("%s\n", c.notices[0].c_str());
  Compiled air = test::compileInline(column(101325, ""));
  EXPECT_EQ(air.model.gas.timeStep, 2.5e-5);  // the default where it is safe
  EXPECT_FALSE(hasNotice(air.notices, "gas.time_step"));
}

// the shear-mode bound is the real onset at 0.01 atm (the implicit pressure damps the compressional
// mode there, c DT / h ~ 14): the guard bypassed, DT at the bound runs, 15 % past it blows up;
// at 100 x the viscosity as well (c DT / h < 1) the guard's compressional bound is the one that holds
double runColumnAt(double share, double seconds, double viscosity = 1.8e-5, bool shearMode = true) {
  Compiled c = test::compileInline(column(1013.25, "", viscosity));
  Model& m = c.model;
  const StabilityLimits L = stabilityLimits(m);
  m.gas.timeStep = share * (shearMode ? L.gasShearModeStep : L.gasViscousStep);
  m.gasTimeStep = m.gas.timeStep;
  finalizeTimeStep(m, 0, "time.particle_step");
  initGasState(m, c.state);
  Workspace w;
  prepareWorkspace(m, c.state, w, 1);
  while (c.state.time < seconds) step(m, c.state, w);
  return c.state.time;
}

TEST(Guard, ViscousLimitIsTheMeasuredOnsetOfTheInstability) {
  EXPECT_NO_THROW(runColumnAt(1.0, 0.05));
  EXPECT_NO_THROW(runColumnAt(1.0, 0.003, 1.8e-3, false));  // 0.01 atm and 100 x mu: nu = 1.5 m^2/s
  try {
    runColumnAt(1.15, 0.05);
    FAIL() << "no instability 15 % past the viscous limit";
  } catch (const Instability& e) {
    std::printf("1.15 x the viscous limit: %s\n", e.what());
    EXPECT_TRUE(e.check.rfind("gas", 0) == 0) << e.check;
    EXPECT_LT(e.time, 0.05);
  }
}

constexpr const char* kBed = R"toml(
[[species]]
name = "glass"
radius = 100e-6
count = 20
[box]
size = [2e-3, 1e-3, 4e-3]
[vibration]
frequency = 50
amplitude = 0.2e-3
[contact]
normal_stiffness = 20
[time]
particle_step = 1e-5
)toml";

TEST(Guard, GivenParticleStepIsKeptAndAStifferSpringRefused) {
  Compiled c = test::compileInline(kBed);
  EXPECT_EQ(c.model.particleTimeStep, 1e-5);
  Controls k = currentControls(c.model);
  k.friction = 0.3;  // an unrelated change keeps the given step (it used to fall back to K_N)
  applyControls(k, c.model, c.state);
  EXPECT_EQ(c.model.particleTimeStep, 1e-5);
  const double limit = stabilityLimits(c.model).particleStep;
  const double kMax = 20 * std::pow(limit / 1e-5, 2);  // t_contact ~ 1/sqrt(k_n)
  k.normalStiffness = 1.02 * kMax;
  try {
    applyControls(k, c.model, c.state);
    FAIL() << "no SceneError";
  } catch (const SceneError& e) {
    std::printf("%s\n", e.what());
    EXPECT_EQ(e.key, "contact.normal_stiffness");
    EXPECT_NEAR(std::stod(e.allowed.substr(3)), kMax, 1e-5 * kMax);
  }
  EXPECT_EQ(c.model.pair(0, 0).normalStiffness, 20);
  k.normalStiffness = 0.98 * kMax;
  applyControls(k, c.model, c.state);
  EXPECT_EQ(c.model.particleTimeStep, 1e-5);
  EXPECT_GE(minimumStepsPerContact(c.model), kMinStepsPerContact);
}

TEST(Guard, AutomaticParticleStepShortenedForABroadSizeDistribution) {
  // K_N = 5 on the mean radius leaves the smallest beads (mean - 4 sigma) below 5 steps
  Compiled c = test::compileInline(R"toml(
[[species]]
radius = 100e-6
radius_sigma = 30e-6
radius_truncation = 2.5
count = 10
[box]
size = [2e-3, 1e-3, 4e-3]
[time]
steps_per_contact = 5
)toml");
  ASSERT_TRUE(hasNotice(c.notices, "time.steps_per_contact")) << (c.notices.empty() ? "" : c.notices[0]);
  EXPECT_NEAR(minimumStepsPerContact(c.model), kMinStepsPerContact, 1e-9);
}

TEST(Guard, PlateStrokeMustFitBetweenBedAndLid) {
  Compiled c = test::compileInline(kBed);
  const StabilityLimits L = stabilityLimits(c.model);
  // 20 beads settled at 0.6 over 2 x 1 mm: 20 (4/3 pi r^3) / (0.6 * 2e-6) m
  const double bed = 20 * 4.0 / 3 * M_PI * 1e-12 / (0.6 * 2e-6);
  EXPECT_NEAR(c.model.bedHeight, bed, 1e-12);
  EXPECT_NEAR(L.headroom, 4e-3 - bed, 1e-12);
  Controls k = currentControls(c.model);
  k.amplitude = 1.01 * L.headroom / 2;
  try {
    applyControls(k, c.model, c.state);
    FAIL() << "no SceneError";
  } catch (const SceneError& e) {
    std::printf("%s\n", e.what());
    EXPECT_EQ(e.key, "vibration.amplitude");
    EXPECT_EQ(e.allowed, "<= " + formatNumber(L.headroom / 2) + " m");
  }
  k.amplitude = 0.99 * L.headroom / 2;
  EXPECT_NO_THROW(applyControls(k, c.model, c.state));
  // the same from a scene file
  Scene s = parseScene(kBed, "bed.toml");
  applyOverride(s, "vibration.amplitude=2e-3");
  try {
    compileScene(s);
    FAIL() << "no SceneError";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.file, "--set");
    EXPECT_EQ(e.key, "vibration.amplitude");
  }
  // without a lid the stroke is not limited by the box
  applyOverride(s, R"(box.walls=["x-","x+","y-","y+","z-"])");
  EXPECT_NO_THROW(compileScene(s));
}

// max overlap / d of a vibrated vacuum bed over `seconds`, measured every particle step
double measuredMaxOverlap(Compiled& c, double seconds) {
  Workspace w;
  prepareWorkspace(c.model, c.state, w, 1);
  double worst = 0;
  while (c.state.time < seconds) {
    step(c.model, c.state, w);
    worst = std::max(worst, w.maxOverlapRatio);
  }
  return worst;
}

TEST(Guard, ExpectedOverlapBoundsAMeasuredVibratedBed) {
  // 150 glass beads, 55 Hz, Gamma = 11: the estimate (landing at 2 A w) against the largest
  // overlap measured over 6 cycles, for a soft and a stiff spring
  for (double kn : {20.0, 2000.0}) {
    Compiled c = test::compileInline(R"toml(
[[species]]
name = "glass"
radius = 100e-6
count = 150
[box]
size = [2e-3, 0.6e-3, 6e-3]
[vibration]
frequency = 55
gamma = 11
[check]
max_overlap = 0.5
[contact]
normal_stiffness = )toml" + formatNumber(kn) + "\n");
    const double expected = stabilityLimits(c.model).expectedOverlap;
    const double measured = measuredMaxOverlap(c, 6 / 55.0);
    std::printf("k_n = %g N/m: expected overlap %.4f d, measured max %.4f d over 6 cycles\n", kn, expected, measured);
    EXPECT_GE(expected, measured);
    EXPECT_LT(expected, 2 * measured);
  }
}

TEST(Guard, OverlapIsANoticeUnlessStrict) {
  const std::string scene = std::string(kBed) + "[check]\nmax_overlap = 0.3\n";
  Scene s = parseScene(scene, "bed.toml");
  applyOverride(s, "vibration.amplitude=0.9e-3");
  applyOverride(s, "vibration.frequency=55");
  applyOverride(s, "time.particle_step=0");
  Compiled soft = compileScene(s);
  ASSERT_TRUE(hasNotice(soft.notices, "expected overlap"));
  std::printf("%s\n", soft.notices.back().c_str());
  const StabilityLimits L = stabilityLimits(soft.model);
  applyOverride(s, "check.strict_overlap=true");
  try {
    compileScene(s);
    FAIL() << "no SceneError";
  } catch (const SceneError& e) {
    std::printf("%s\n", e.what());
    EXPECT_EQ(e.key, "contact.normal_stiffness");
    EXPECT_EQ(e.allowed, ">= " + formatNumber(L.overlapSafeStiffness) + " N/m");
  }
  applyOverride(s, "contact.normal_stiffness=" + formatNumber(1.001 * L.overlapSafeStiffness));
  Compiled stiff = compileScene(s);
  EXPECT_LE(stabilityLimits(stiff.model).expectedOverlap, kOverlapTarget);
}

TEST(Guard, PressureControlRefusedWhenTheGivenGasStepBecomesUnstable) {
  Compiled c = test::compileInline(column(101325, "time_step = 2.5e-5"));
  Controls k = currentControls(c.model);
  k.gasPressure = 1013.25;
  double pSafe = 0;
  try {
    applyControls(k, c.model, c.state);
    FAIL() << "no SceneError";
  } catch (const SceneError& e) {
    std::printf("%s\n", e.what());
    EXPECT_EQ(e.key, "gas.pressure");
    pSafe = std::stod(e.allowed.substr(3));
  }
  EXPECT_EQ(c.model.gas.initialPressure, 101325);
  k.gasPressure = 1.01 * pSafe;
  EXPECT_NO_THROW(applyControls(k, c.model, c.state));
  EXPECT_EQ(c.model.gas.timeStep, 2.5e-5);
  // automatic DT: shortened with a notice at 0.01 atm, back to the default at 1 atm
  Compiled a = test::compileInline(column(101325, ""));
  Controls low = currentControls(a.model);
  low.gasPressure = 1013.25;
  const std::vector<std::string> notices = applyControls(low, a.model, a.state);
  EXPECT_TRUE(hasNotice(notices, "gas.time_step"));
  EXPECT_LT(a.model.gas.timeStep, 2.5e-5);
  Controls high = currentControls(a.model);
  high.gasPressure = 101325;
  applyControls(high, a.model, a.state);
  EXPECT_EQ(a.model.gas.timeStep, 2.5e-5);
}

TEST(Guard, DragRelaxationTimeIsANotice) {
  // 10 um glass at 100 x the air viscosity: tau_p = m / (6 pi mu R F(0, 0.4)) ~ DT
  Compiled c = test::compileInline(R"toml(
[[species]]
radius = 10e-6
count = 100
[box]
size = [1e-3, 0.2e-3, 2e-3]
[gas]
pressure = 101325
viscosity = 1.8e-3
cells = [5, 1, 10]
)toml");
  const StabilityLimits L = stabilityLimits(c.model);
  const double m = 2525 * 4.0 / 3 * M_PI * 1e-15;
  const double tau = m / (6 * M_PI * 1.8e-3 * 10e-6 * dragFactor(DragClosure::ErgunWenYu, 0, 0.4));
  std::printf("tau_p = %.3e s, DT = %.3e s\n", L.dragRelaxationTime, c.model.gas.timeStep);
  EXPECT_NEAR(L.dragRelaxationTime, tau, 1e-12 * tau);
  EXPECT_TRUE(hasNotice(c.notices, "drag relaxation"));
}

}  // namespace
}  // namespace vibrobed::sim
