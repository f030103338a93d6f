// Tests sim/analysis/cycle_average.cpp: vibration phase, phase-binned averages, packing fraction.
#include "sim/analysis/cycle_average.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vibrobed::sim {
namespace {

TEST(CycleAverage, PhaseStartsAtEquilibriumGoingUp) {
  Vibration v;
  v.frequency = 50, v.amplitude = 1e-3, v.startTime = 0.1;
  EXPECT_DOUBLE_EQ(vibrationPhase(v, 0.05), 0.0);  // resting before the start
  EXPECT_NEAR(vibrationPhase(v, 0.1 + 0.005), 0.25, 1e-9);
  EXPECT_NEAR(vibrationPhase(v, 0.1 + 3 * 0.02 + 0.015), 0.75, 1e-9);
  const BoxMotion quarter = boxMotionAt(v, 0.1 + 0.005);
  EXPECT_NEAR(quarter.z, 2e-3, 1e-12);  // top of the stroke at phase 1/4
}

TEST(CycleAverage, AveragesPerPhaseBin) {
  CycleAccumulator acc(4);
  for (int cycle = 0; cycle < 3; ++cycle) {
    acc.add(0.1, 1.0 + cycle, 0.5, 0);
    acc.add(0.6, 2.0, 0.4 + 0.1 * cycle, 1e-3);
  }
  acc.add(0.99999, 7.0, 0.3, 0);
  EXPECT_EQ(acc.samples(0), 3);
  EXPECT_EQ(acc.samples(1), 0);
  EXPECT_EQ(acc.samples(3), 1);
  EXPECT_DOUBLE_EQ(acc.meanGap(0), 2.0);
  EXPECT_NEAR(acc.meanPackingFraction(2), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(acc.meanHRel(2), 1e-3);
  EXPECT_DOUBLE_EQ(acc.meanGap(1), 0.0);  // empty bin
  EXPECT_DOUBLE_EQ(acc.binCentre(1), 0.375);
}

TEST(CycleAverage, PackingFractionOfCubicLattice) {
  // 10 x 10 x 10 simple cubic lattice of spheres (r = 50 um, spacing d) lifted by a gap of 0.2 mm
  const double r = 50e-6, d = 2 * r, gap = 2e-4;
  Model model;
  model.box.size = {10 * d, 10 * d, 1e-2};
  State state;
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i) {
        state.position.push_back({(i + 0.5) * d, (j + 0.5) * d, gap + (k + 0.5) * d});
        state.radius.push_back(r);
        state.invMass.push_back(1);
        state.species.push_back(0);
      }
  state.nParticles = 1000;
  const BedExtent e = measureBedExtent(model, state);
  EXPECT_NEAR(e.bottom, gap, 1e-12);
  EXPECT_NEAR(e.top, gap + 9.5 * d, 1e-12);  // the top 5 % are all in the top layer
  EXPECT_NEAR(e.solidsVolume, 1000 * 4.0 / 3.0 * M_PI * r * r * r, 1e-18);
  // phi = 1000 V_p / (100 d^2 * 9.5 d) = (pi / 6) * 10 / 9.5
  EXPECT_NEAR(e.packingFraction, M_PI / 6 * 10 / 9.5, 1e-9);
}

}  // namespace
}  // namespace vibrobed::sim
