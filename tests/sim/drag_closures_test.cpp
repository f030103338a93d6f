// Tests of sim/coupling/drag_closures.cpp: P4, closure values against 30-digit references.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "sim/coupling/drag_closures.h"
#include "sim/verification/gas_cases.h"

using namespace vibrobed::sim;

TEST(DragClosures, MatchHandComputedValues) {
  const CaseResult r = verifyClosures();
  std::printf("%s %s measured=%s target=%s\n", r.name.c_str(), r.pass ? "PASS" : "FAIL", r.measured.c_str(), r.target.c_str());
  EXPECT_TRUE(r.pass);
}

TEST(DragClosures, StokesLimitAndBranches) {
  // eq. 2.12 upper branch at eps = 1, Re = 0 is Stokes drag (F = 1); Beetstra's Stokes part at eps = 1 is 1 too
  EXPECT_DOUBLE_EQ(ergunWenYu(0, 1), 1.0);
  EXPECT_DOUBLE_EQ(beetstra(0, 1), 1.0);
  EXPECT_DOUBLE_EQ(ergunWenYu(0, 0.5), 150.0 / 18.0);
  EXPECT_EQ(dragFactor(DragClosure::Beetstra, 3, 0.6), beetstra(3, 0.6));
  EXPECT_EQ(dragFactor(DragClosure::ErgunWenYu, 3, 0.6), ergunWenYu(3, 0.6));
}
