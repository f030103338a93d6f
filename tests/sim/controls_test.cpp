// Tests sim/controls.cpp: applyControls re-derives pairs and the time step, keeps the vibration
// phase, rejects invalid values without touching the model.
#include "sim/controls.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/errors.h"
#include "sim/vibration.h"
#include "support/fixture.h"

namespace vibrobed::sim {
namespace {

constexpr const char* kScene = R"toml(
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
friction = 0.2
wall_friction = 0.3
)toml";

TEST(ControlsTest, CurrentControlsReadTheModel) {
  Compiled c = test::compileInline(kScene);
  const Controls now = currentControls(c.model);
  EXPECT_DOUBLE_EQ(now.frequency, 50);
  EXPECT_DOUBLE_EQ(now.amplitude, 0.2e-3);
  EXPECT_DOUBLE_EQ(now.friction, 0.2);
  EXPECT_DOUBLE_EQ(now.wallFriction, 0.3);
  EXPECT_DOUBLE_EQ(now.normalStiffness, 20);
}

TEST(ControlsTest, StiffnessChangeMovesTheTimeStep) {
  Compiled c = test::compileInline(kScene);
  const double dt = c.model.particleTimeStep;
  Controls k = currentControls(c.model);
  k.normalStiffness = 80;  // 4x stiffer: contacts twice as short, so is Delta t (eq. 2.20)
  applyControls(k, c.model, c.state);
  EXPECT_NEAR(c.model.particleTimeStep, dt / 2, 1e-3 * dt);
  EXPECT_DOUBLE_EQ(c.model.pair(0, 0).normalStiffness, 80);
  EXPECT_DOUBLE_EQ(c.model.wallPairs[0].normalStiffness, 80);
  EXPECT_DOUBLE_EQ(c.model.pair(0, 0).friction, 0.2);  // untouched fields stay
  const PairParameters expected = derivePair(80, 0, c.model.pair(0, 0).restitutionNormal,
                                             c.model.pair(0, 0).restitutionTangential, 0.2);
  EXPECT_DOUBLE_EQ(c.model.pair(0, 0).normalDamping, expected.normalDamping);
}

TEST(ControlsTest, FrictionToZeroSwitchesHistoryOff) {
  Compiled c = test::compileInline(kScene);
  Controls k = currentControls(c.model);
  k.friction = 0;
  k.wallFriction = 0;
  applyControls(k, c.model, c.state);
  EXPECT_FALSE(c.model.tangentialHistory);
  EXPECT_DOUBLE_EQ(c.model.wallPairs[0].friction, 0);
}

TEST(ControlsTest, FrequencyChangeKeepsThePhase) {
  Compiled c = test::compileInline(kScene);
  c.state.time = 0.0123;
  const double phase = c.model.vibration.omega() * (c.state.time - c.model.vibration.startTime);
  Controls k = currentControls(c.model);
  k.frequency = 70;
  applyControls(k, c.model, c.state);
  EXPECT_NEAR(c.model.vibration.omega() * (c.state.time - c.model.vibration.startTime), phase, 1e-9);
  EXPECT_DOUBLE_EQ(c.model.vibration.frequency, 70);
}

TEST(ControlsTest, InvalidValuesThrowAndLeaveTheModel) {
  Compiled c = test::compileInline(kScene);
  Controls k = currentControls(c.model);
  k.amplitude = 3e-3;  // stroke 6 mm > box height 4 mm
  k.friction = 0.5;
  try {
    applyControls(k, c.model, c.state);
    FAIL() << "no SceneError";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.key, "vibration.amplitude");
  }
  EXPECT_DOUBLE_EQ(c.model.vibration.amplitude, 0.2e-3);
  EXPECT_DOUBLE_EQ(c.model.pair(0, 0).friction, 0.2);
  k = currentControls(c.model);
  k.gasPressure = -1;
  EXPECT_THROW(applyControls(k, c.model, c.state), SceneError);
  EXPECT_FALSE(c.model.gas.enabled);
}

}  // namespace
}  // namespace vibrobed::sim

namespace vibrobed::sim {
namespace {

TEST(ControlsTest, GasPressureSwitchesVacuumAndAir) {
  Compiled c = test::compileInline(kScene);
  ASSERT_FALSE(c.model.gas.enabled);
  EXPECT_EQ(currentControls(c.model).gasPressure, 0);
  // vacuum -> air: the default grid of a [gas] table, DT and sub-steps follow
  Controls air = currentControls(c.model);
  air.gasPressure = 101325;
  applyControls(air, c.model, c.state);
  EXPECT_TRUE(c.model.gas.enabled);
  EXPECT_EQ(c.model.gas.initialPressure, 101325);
  EXPECT_GT(c.model.particleStepsPerGasStep, 1);
  EXPECT_NEAR(c.model.particleTimeStep * c.model.particleStepsPerGasStep, c.model.gas.timeStep, 1e-15);
  ASSERT_EQ(static_cast<int>(c.state.gas.pressure.size()), c.model.gas.nCells());
  Workspace work;
  prepareWorkspace(c.model, c.state, work, 1);
  for (int k = 0; k < 20; ++k) step(c.model, c.state, work);
  // 10 bar: the gas restarts hydrostatic at the new pressure
  Controls dense = currentControls(c.model);
  dense.gasPressure = 1e6;
  applyControls(dense, c.model, c.state);
  double pMin = 1e300;
  for (double p : c.state.gas.pressure) pMin = std::min(pMin, p);
  EXPECT_GT(pMin, 0.99e6);
  // back to vacuum: no gas stages, one particle step per step()
  Controls vacuum = currentControls(c.model);
  vacuum.gasPressure = 0;
  applyControls(vacuum, c.model, c.state);
  EXPECT_FALSE(c.model.gas.enabled);
  EXPECT_EQ(c.model.particleStepsPerGasStep, 1);
}

TEST(ControlsTest, LabFrameKeepsTheAmplitudeAndThePlateStroke) {
  // the lab-frame grid spans the stroke of the scene's amplitude (thesis §2.3, docs/scenes.md)
  Compiled c = test::compileInline(R"toml(
[[species]]
name = "none"
radius = 100e-6
count = 0
[box]
size = [2e-3, 1e-3, 4e-3]
[vibration]
frequency = 50
amplitude = 0.2e-3
[gas]
frame = "lab"
moving_walls = "bottom"
boundary.top = "pressure"
cells = [4, 1, 10]
)toml");
  Controls next = currentControls(c.model);
  next.amplitude = 0.3e-3;
  EXPECT_THROW(applyControls(next, c.model, c.state), SceneError);
  EXPECT_DOUBLE_EQ(c.model.vibration.amplitude, 0.2e-3);
  next = currentControls(c.model);
  next.frequency = 2e4 / 2;  // 10 kHz: 0.31 mm per gas step, more than half of a 0.42 mm cell
  EXPECT_THROW(applyControls(next, c.model, c.state), SceneError);
  next.frequency = 80;
  applyControls(next, c.model, c.state);
  EXPECT_DOUBLE_EQ(c.model.vibration.frequency, 80);
}

}  // namespace
}  // namespace vibrobed::sim
