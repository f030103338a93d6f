// Tests of sim/gas/moving_walls.cpp and the lab-frame gas (thesis §2.3, appendix B in the lab frame):
// plate positions and wall volumes (eqs. 2.30-2.33), the coupling shares (eqs. 2.44-2.46), and the
// verification cases G1-G4 and P1 with the grid fixed in the lab and the plates moving through it.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "sim/errors.h"
#include "sim/gas/flow_solver.h"
#include "sim/step.h"
#include "sim/workspace.h"
#include "sim/gas/compile_gas.h"
#include "sim/gas/moving_walls.h"
#include "sim/scene/compile_scene.h"
#include "sim/verification/gas_cases.h"
#include "sim/vibration.h"

using namespace vibrobed::sim;

namespace {
void report(const CaseResult& r) {
  std::printf("%s %s measured=%s target=%s\n", r.name.c_str(), r.pass ? "PASS" : "FAIL", r.measured.c_str(), r.target.c_str());
  for (const auto& d : r.details) std::printf("    %s\n", d.c_str());
}

// the thesis column (§2.4.1) in the lab frame: 8.25 mm box, A = 0.9 mm, 55 Hz
Model labColumn(const std::string& extra) {
  Model m;
  m.box.size = {8.25e-3, 6.5e-4, 8.25e-3};
  m.vibration.amplitude = 9e-4;
  m.vibration.frequency = 55;
  const std::string cells = extra.find("cells") == std::string::npos ? "cells = [25, 1, 25]\n" : "";
  const Scene scene = parseScene("[gas]\n" + cells + "frame = \"lab\"\n" + extra);
  SceneReader reader(scene);
  compileGas(reader, m);
  reader.checkAllKeysUsed();
  return m;
}
}  // namespace

TEST(MovingWalls, LabGridSpansThePlateStroke) {
  // rigid box: grid from the lowest bottom (z = 0) to the highest top (L + 2A): 10.05 mm, 25 cells
  const Model rigid = labColumn("");
  EXPECT_TRUE(rigid.gas.labFrame());
  EXPECT_NEAR(rigid.gas.cellSize[2], (8.25e-3 + 1.8e-3) / 25, 1e-15);
  EXPECT_DOUBLE_EQ(rigid.gas.cellSize[0], 3.3e-4);
  // piston: the top fixed at its mean position L + A
  const Model piston = labColumn("moving_walls = \"bottom\"\n");
  EXPECT_TRUE(piston.gas.bottomMoves);
  EXPECT_FALSE(piston.gas.topMoves);
  EXPECT_NEAR(piston.gas.cellSize[2], (8.25e-3 + 0.9e-3) / 25, 1e-15);
  // eq. 2.22: at t = 0 the box is at z = A, the plates at A and L + A
  const PlatePositions p = platePositionsAt(piston, 0);
  EXPECT_NEAR(p.bottom, 9e-4, 1e-15);
  EXPECT_NEAR(p.top, 9.15e-3, 1e-15);
  EXPECT_NEAR(p.vBottom, 9e-4 * 2 * M_PI * 55, 1e-12);
  EXPECT_EQ(p.vTop, 0);
  // eq. 2.38 in nearly empty cells: the thesis's 1e-6 unless given
  EXPECT_DOUBLE_EQ(rigid.gas.nearlyEmptyTolerance, 1e-6);
  EXPECT_DOUBLE_EQ(labColumn("tolerance_nearly_empty = 1e-9\n").gas.nearlyEmptyTolerance, 1e-9);
}

TEST(MovingWalls, WallFractionOfACutLayer) {
  // eq. 2.32 for a plate a quarter into layer 2; eq. 2.45's staggered fraction; eqs. 2.44-2.46 shares
  const Model m = labColumn("");
  const double h = m.gas.cellSize[2];
  PlatePositions p;
  p.bottom = 2.25 * h;
  p.top = 20.6 * h;
  EXPECT_DOUBLE_EQ(layerOpenFraction(m.gas, p, 1), 0.0);
  EXPECT_NEAR(layerOpenFraction(m.gas, p, 2), 0.75, 1e-12);
  EXPECT_DOUBLE_EQ(layerOpenFraction(m.gas, p, 3), 1.0);
  EXPECT_NEAR(layerOpenFraction(m.gas, p, 20), 0.6, 1e-12);
  EXPECT_NEAR(staggeredOpenFraction(m.gas, p, 3), 1.0, 1e-12);  // plate under the staggered cell (fig. 2.8 left)
  double lo, hi;
  layerShares(m.gas, p, 2, lo, hi);
  // eq. 2.44: the face above gets beta_1 / (2 eps_wall) = beta_1 / 1.5 of the cut cell
  EXPECT_NEAR(hi, 0.5 / 0.75, 1e-12);
  EXPECT_NEAR(lo, 1 - 0.5 / 0.75, 1e-12);
  // plate above the centre (fig. 2.8 right, eq. 2.46): the whole cut cell goes to the face above
  p.bottom = 2.7 * h;
  layerShares(m.gas, p, 2, lo, hi);
  EXPECT_DOUBLE_EQ(hi, 1.0);
  EXPECT_NEAR(staggeredOpenFraction(m.gas, p, 3), 0.8, 1e-12);
  layerShares(m.gas, p, 10, lo, hi);
  EXPECT_DOUBLE_EQ(lo, 0.5);
}

TEST(MovingWalls, LabFrameSceneErrors) {
  auto fails = [](const std::string& extra, const std::string& key) {
    try {
      labColumn(extra);
    } catch (const SceneError& e) {
      EXPECT_EQ(e.key, key) << e.what();
      return true;
    }
    return false;
  };
  EXPECT_TRUE(fails("boundary.top = \"pressure\"\n", "gas.moving_walls"));  // an open end cannot move
  EXPECT_TRUE(fails("boundary.left = \"inflow\"\nboundary.left_velocity = 0.1\n", "gas.boundary.left"));
  EXPECT_TRUE(fails("time_step = 1e-3\n", "gas.time_step"));  // plate moves more than half a cell per step
  EXPECT_TRUE(fails("cells = [25, 1, 2]\n", "gas.cells"));     // plates closer than two cells
  EXPECT_TRUE(fails("grid_bottom = 1e-3\n", "gas.grid_bottom"));  // above the lowest plate position
  // the box frame vibrates the whole box
  Model m;
  m.box.size = {8.25e-3, 6.5e-4, 8.25e-3};
  const Scene scene = parseScene("[gas]\nmoving_walls = \"bottom\"\n");
  SceneReader reader(scene);
  EXPECT_THROW(compileGas(reader, m), SceneError);
}

// particles with a lab-frame piston (issue 8 item 2, tests/sim/particle_frame_test.cpp): they stay
// in the piston's frame, the side walls and the top are fixed in the lab and move with -v_box there
TEST(MovingWalls, LabFramePistonWithParticlesMovesTheOtherWalls) {
  const std::string scene = R"([box]
size = [2e-3, 1e-3, 4e-3]
[[species]]
name = "glass"
radius = 1e-4
count = 10
[vibration]
frequency = 55
amplitude = 1e-4
[gas]
frame = "lab"
moving_walls = "bottom"
cells = [4, 1, 8]
)";
  const Compiled c = compileScene(parseScene(scene, "lab.toml"));
  EXPECT_TRUE(c.model.movingPlanes);
  EXPECT_FALSE(c.model.frameFixed);
  for (const Plane& p : c.model.planes) EXPECT_EQ(p.motion, p.name == "z-" ? 0.0 : -1.0) << p.name;
}

// appendix B in the lab frame at reduced duration (the thesis durations: MovingWallsLong)
TEST(MovingWalls, ClosedColumnLabFrame) {
  const CaseResult r = verifyClosedColumn("G1", 1.0, 1.8e-5, 2.5e-5, 1.0, true);
  report(r);
  EXPECT_TRUE(r.pass);
}

TEST(MovingWalls, OpenColumnLabFrame) {
  const CaseResult r = verifyOpenColumn(0.5, true);
  report(r);
  EXPECT_TRUE(r.pass);
}

TEST(MovingWalls, FluidizedColumnLabFrame) {
  const CaseResult r = verifyFluidizedColumn(1.0, true);
  report(r);
  EXPECT_TRUE(r.pass);
}

TEST(MovingWalls, MassConservationWithCellChanges) {
  // 0.3 s = 16.5 periods: the bottom and top plates each change layer 8 times a period
  const CaseResult r = verifyMassConservation(0.3, true);
  report(r);
  EXPECT_TRUE(r.pass);
}

TEST(MovingWalls, PackedBedPlateInTheLowestCell) {
  // thesis table 2.1: the plate at 0 ... 87.5 % of the lowest cell, one column of the bed
  const CaseResult r = verifyPackedBed(1, {0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875}, 3000, 0, true);
  report(r);
  EXPECT_TRUE(r.pass);
}

TEST(MovingWallsLong, AppendixBLabFrameThesisSize) {
  for (const char* name : {"G1", "G2", "G3", "P1"})
    for (const CaseResult& r : runVerifyCase(name, true)) {
      report(r);
      EXPECT_TRUE(r.pass) << r.name;
    }
}

TEST(MovingWallsLong, MassConservationSevenSecondsLabFrame) {
  const CaseResult r = verifyMassConservation(7.0, true);
  report(r);
  EXPECT_TRUE(r.pass);
}

TEST(MovingWalls, PistonOpenTopThesisAmplitude) {
  // only the bottom moves (Gamma = 11 at 55 Hz, A = 0.9 mm = 2.5 cells), open top; 5 periods here,
  // 2 s in MovingWallsLong
  const CaseResult r = verifyPiston("piston", 55, 0.9e-3, 25, 5);
  report(r);
  EXPECT_TRUE(r.pass);
}

TEST(MovingWalls, PistonAmplitudeOfSeveralCells) {
  // A = 2.2 mm = 5.4 cells of 0.41 mm at 25 Hz (Gamma = 5.5)
  const CaseResult r = verifyPiston("piston-large", 25, 2.2e-3, 25, 2);
  report(r);
  EXPECT_TRUE(r.pass);
}

TEST(MovingWalls, PlateNearACellTopShort) {
  const CaseResult r = verifyPlateNearCellTop(100);
  report(r);
  EXPECT_TRUE(r.pass);
}

TEST(MovingWallsLong, PistonTwoSeconds) {
  const CaseResult r = verifyPiston("piston-2s", 55, 0.9e-3, 25, 110);
  report(r);
  EXPECT_TRUE(r.pass);
}

TEST(MovingWallsStress, PlateNearACellTopTenThousandPeriods) {
  const CaseResult r = verifyPlateNearCellTop(1e4);
  report(r);
  EXPECT_TRUE(r.pass);
}

namespace {
// a small S1-like bed (thesis ch. 4 parameters) in a rigid box, box- or lab-frame gas
std::string smallBed(const std::string& gasExtra) {
  return R"([scene]
seed = 3
[box]
size = [1.32e-3, 0.65e-3, 5e-3]
[[species]]
name = "bronze"
density = 8900
radius = 55e-6
count = 100
[[species]]
name = "glass"
density = 2525
radius = 55e-6
count = 300
[contact]
normal_stiffness = 20.0
restitution_normal = 0.97
restitution_tangential = 0.33
friction = 0.1
[vibration]
frequency = 55.0
amplitude = 0.9e-3
[packing]
settle_time = 0.02
[check]
max_overlap = 0.3
[gas]
)" + gasExtra;
}

struct BedRun {
  double meanHeight = 0, pressureDrop = 0, massChange = 0;
};

BedRun runBed(const std::string& gasExtra, double seconds) {
  Compiled c = compileScene(parseScene(smallBed(gasExtra), "bed.toml"));
  Workspace work;
  prepareWorkspace(c.model, c.state, work, 1);
  BedRun r;
  long long samples = 0;
  while (c.state.time < seconds) {
    step(c.model, c.state, work);
    if (c.state.time < 0) continue;
    const GasStats st = gasStats(c.model, c.state, work);
    r.pressureDrop += st.bedPressureDrop;
    r.massChange = std::max(r.massChange, std::fabs(st.relativeMassChange));
    double z = 0;
    for (const Vec3& x : c.state.position) z += x.z / c.state.nParticles;
    r.meanHeight += z;
    ++samples;
  }
  r.meanHeight /= samples;
  r.pressureDrop /= samples;
  return r;
}
}  // namespace

TEST(MovingWalls, LabFrameGasWithABedConservesMass) {
  // the particles stay in the box frame and exchange with the lab-frame gas at lab positions and
  // velocities (coupling/drag.cpp); one period
  const BedRun lab = runBed("frame = \"lab\"\ncells = [4, 1, 17]\n", 0.018);
  std::printf("lab frame: mean particle height %.4f mm, gas mass change %.2e\n", 1e3 * lab.meanHeight, lab.massChange);
  EXPECT_LT(lab.massChange, 1e-11);
  EXPECT_GT(lab.meanHeight, 0.5e-3);
  EXPECT_LT(lab.meanHeight, 3e-3);
}

TEST(MovingWallsLong, LabFrameBedBetweenBoxFrameGrids) {
  // over the first 3 periods the bed's mean height depends on the gas cell height at the plate
  // (box frame, seed 3: 1.78 / 1.70 / 1.61 mm for 0.5 / 0.42 / 0.33 mm cells); the lab frame on
  // 0.40 mm cells must fall inside the range of the box frame on 0.5 and 0.33 mm cells
  const BedRun coarse = runBed("cells = [4, 1, 10]\n", 0.055);
  const BedRun fine = runBed("cells = [4, 1, 15]\n", 0.055);
  const BedRun lab = runBed("frame = \"lab\"\ncells = [4, 1, 17]\n", 0.055);
  std::printf("mean particle height: box 0.5 mm cells %.4f mm, box 0.33 mm cells %.4f mm, lab 0.40 mm cells %.4f mm\n",
              1e3 * coarse.meanHeight, 1e3 * fine.meanHeight, 1e3 * lab.meanHeight);
  EXPECT_LT(lab.massChange, 1e-11);
  EXPECT_GT(lab.meanHeight, fine.meanHeight);
  EXPECT_LT(lab.meanHeight, coarse.meanHeight);
}
