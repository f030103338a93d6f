// The gas stages inside step() (sim/step.cpp): a small vibrated bed with gas through
// compileScene, and the vacuum switch. Exercises compileGas, initGasState and the re-sort.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "sim/gas/flow_solver.h"
#include "support/fixture.h"

using namespace vibrobed;

namespace {
const char* kBed = R"(
[box]
size = [1.65e-3, 0.65e-3, 4e-3]
[[species]]
name = "glass"
density = 2525
radius = 55e-6
count = 400
[contact]
normal_stiffness = 20
restitution_normal = 0.97
restitution_tangential = 0.33
friction = 0.1
[vibration]
amplitude = 0.2e-3
frequency = 55
[neighbor]
sort_every = 2
[gas]
cells = [5, 1, 10]
time_step = 2.5e-5
)";
}  // namespace

TEST(GasStep, VibratedBedConservesGasMassThroughStep) {
  sim::Compiled c = test::compileInline(kBed);
  ASSERT_TRUE(c.model.gas.enabled);
  EXPECT_GT(c.model.particleStepsPerGasStep, 1);
  EXPECT_NEAR(c.model.particleTimeStep * c.model.particleStepsPerGasStep, c.model.gas.timeStep, 1e-18);
  sim::Workspace work;
  sim::prepareWorkspace(c.model, c.state, work, 2);
  const double m0 = sim::gasMass(c.model, c.state);
  double minEps = 1;
  while (c.state.time < 0.02) sim::step(c.model, c.state, work);
  for (double e : c.state.gas.voidFraction) minEps = std::min(minEps, e);
  double maxU = 0;
  for (int d = 0; d < 3; ++d)
    for (double u : c.state.gas.velocity[d]) maxU = std::max(maxU, std::fabs(u));
  std::printf("max box-frame gas speed %.3e m/s, mass %.17e -> %.17e kg\n", maxU, m0, sim::gasMass(c.model, c.state));
  EXPECT_GT(maxU, 0.0);
  const sim::GasStats st = sim::gasStats(c.model, c.state, work);
  std::printf("gas steps %lld, mass change %.3e, iterations %d, defect %.2e, bed dp %.3f Pa, min eps %.3f, "
              "profile: drag %.3f s, void fraction %.3f s, gas %.3f s of %.3f s\n",
              work.profile.gasSteps, (st.mass - m0) / m0, st.pressureIterations, st.maxMassDefect, st.bedPressureDrop,
              minEps, work.profile.drag, work.profile.voidFraction, work.profile.gas, work.profile.total);
  EXPECT_GT(work.profile.gasSteps, 700);
  EXPECT_LT(std::fabs(st.mass - m0) / m0, 1e-12);
  EXPECT_LT(minEps, 0.9);  // the bed is seen by the gas
  EXPECT_GT(work.neighbors.builds, 2);  // re-sorts happened with the gas coupling arrays held
}

TEST(GasStep, VacuumSceneHasNoGasStages) {
  std::string text = kBed;
  text += "pressure = 0\n";
  sim::Compiled c = test::compileInline(text);
  EXPECT_FALSE(c.model.gas.enabled);
  EXPECT_TRUE(c.state.gas.pressure.empty());
  sim::Workspace work;
  sim::prepareWorkspace(c.model, c.state, work, 1);
  for (int n = 0; n < 10; ++n) sim::step(c.model, c.state, work);
  EXPECT_EQ(work.profile.gasSteps, 0);
  EXPECT_EQ(work.profile.gas, 0.0);
}
