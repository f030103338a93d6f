// Tests of sim/gas/flow_solver.cpp: empty vibrated columns G1-G4 (VALIDATION.md §2).
#include <cstdio>

#include <gtest/gtest.h>

#include "sim/verification/gas_cases.h"

using namespace vibrobed::sim;

namespace {
void report(const CaseResult& r) {
  std::printf("%s %s measured=%s target=%s\n", r.name.c_str(), r.pass ? "PASS" : "FAIL", r.measured.c_str(), r.target.c_str());
  for (const auto& d : r.details) std::printf("    %s\n", d.c_str());
}
}  // namespace

TEST(FlowSolver, ClosedColumnOneAtm) {
  const CaseResult r = verifyClosedColumn("G1", 1.0, 1.8e-5, 2.5e-5, 1.0);
  report(r);
  EXPECT_TRUE(r.pass);
}

TEST(FlowSolver, ClosedColumnHundredAtm) {
  const CaseResult r = verifyClosedColumn("G1-100atm", 100, 1.8e-5, 2.5e-5, 0.5);
  report(r);
  EXPECT_TRUE(r.pass);
}

TEST(FlowSolver, ClosedColumnLowPressure) {
  const CaseResult r = verifyClosedColumn("G1-0.01atm", 0.01, 1.8e-5, 5e-6, 0.25);
  report(r);
  EXPECT_TRUE(r.pass);
}

TEST(FlowSolver, ClosedColumnHighViscosity) {
  const CaseResult r = verifyClosedColumn("G1-mu100", 1.0, 1.8e-3, 5e-6, 0.25);
  report(r);
  EXPECT_TRUE(r.pass);
}

TEST(FlowSolver, OpenColumnNoFlow) {
  const CaseResult r = verifyOpenColumn(0.5);
  report(r);
  EXPECT_TRUE(r.pass);
}

TEST(FlowSolver, FluidizedColumn) {
  const CaseResult r = verifyFluidizedColumn(1.0);
  report(r);
  EXPECT_TRUE(r.pass);
}

TEST(FlowSolver, MassConservation) {
  const CaseResult r = verifyMassConservation(0.2);
  report(r);
  EXPECT_TRUE(r.pass);
}

TEST(FlowSolverLong, ClosedColumnsThesisSize) {
  for (const char* name : {"G1", "G2", "G3"})
    for (const CaseResult& r : runVerifyCase(name)) {
      report(r);
      EXPECT_TRUE(r.pass) << r.name;
    }
}

TEST(FlowSolverLong, MassConservationSevenSeconds) {
  const CaseResult r = verifyMassConservation(7.0);
  report(r);
  EXPECT_TRUE(r.pass);
}
