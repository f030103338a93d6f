// Tests of sim/gas/flow_solver.cpp: empty vibrated columns G1-G4 (VALIDATION.md §2).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "sim/coupling/drag.h"
#include "sim/gas/compile_gas.h"
#include "sim/gas/flow_solver.h"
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

TEST(FlowSolver, StatsAndLabFrameVelocity) {
  Model m;
  m.box.size = {8.25e-3, 6.5e-4, 8.25e-3};
  m.vibration.amplitude = 9e-4;
  m.vibration.frequency = 55;
  const Scene scene = parseScene("[gas]\ncells = [25, 1, 25]\n");
  SceneReader reader(scene);
  compileGas(reader, m);
  State s;
  initGasState(m, s);
  Workspace w;
  for (int n = 0; n < 100; ++n) {
    s.time += m.gas.timeStep;
    solveGas(m, s, w);
  }
  const GasStats st = gasStats(m, s, w);
  std::printf("mass %.9e kg, change %.2e, iterations %d, defect %.2e, bed dp %.4f Pa, %.3e cells/s\n", st.mass,
              st.relativeMassChange, st.pressureIterations, st.maxMassDefect, st.bedPressureDrop, st.cellsPerSecond);
  EXPECT_NEAR(st.mass, 1.1972504710828928 * 8.25e-3 * 6.5e-4 * 8.25e-3, 1e-4 * st.mass);
  EXPECT_LT(std::fabs(st.relativeMassChange), 1e-13);
  EXPECT_GE(st.pressureIterations, 1);
  EXPECT_LT(st.maxMassDefect, 1e-9);
  // closed box: the gas moves with the box in the lab
  const Vec3 u = labGasVelocity(m, s, 12 + 25 * 12);
  EXPECT_NEAR(u.z, boxMotionAt(m.vibration, s.time).v, 1e-5);
  // hydrostatic drop from the floor to the top cell centres (24.5 cells): rho (g + a) dz
  const double a = boxMotionAt(m.vibration, s.time - 0.5 * m.gas.timeStep).a;
  EXPECT_NEAR(st.bedPressureDrop, 1.19725 * (9.81 + a) * 24.5 * 3.3e-4, 2e-3 * std::fabs(st.bedPressureDrop));
}

TEST(FlowSolver, VacuumHasNoGasStats) {
  Model m;
  m.box.size = {1e-3, 1e-3, 1e-3};
  State s;
  initGasState(m, s);
  Workspace w;
  EXPECT_EQ(gasMass(m, s), 0.0);
  EXPECT_EQ(gasStats(m, s, w).mass, 0.0);
  EXPECT_TRUE(s.gas.density.empty());
}
