// Tests of sim/gas/compile_gas.cpp: gas.* keys, defaults, ranges and the vacuum switch.
#include <gtest/gtest.h>

#include "sim/gas/compile_gas.h"

using namespace vibrobed::sim;

namespace {
Model compile(const std::string& text) {
  Model m;
  m.box.size = {8.25e-3, 6.5e-4, 8.25e-3};
  const Scene scene = parseScene(text);
  SceneReader reader(scene);
  compileGas(reader, m);
  reader.checkAllKeysUsed();
  return m;
}
}  // namespace

TEST(CompileGas, DefaultsFromAnEmptyGasTable) {
  const Model m = compile("[gas]\n");
  EXPECT_TRUE(m.gas.enabled);
  EXPECT_EQ(m.gas.cells[0], 25);
  EXPECT_EQ(m.gas.cells[1], 1);
  EXPECT_TRUE(m.gas.twoDimensional());
  EXPECT_DOUBLE_EQ(m.gas.cellSize[0], 3.3e-4);
  EXPECT_DOUBLE_EQ(m.gas.initialPressure, 101325);
  EXPECT_DOUBLE_EQ(m.gas.massDefectTolerance, 1e-9);
  EXPECT_EQ(m.gas.closure, DragClosure::ErgunWenYu);
  for (const auto& b : m.gas.boundary) EXPECT_EQ(b.type, GasBoundary::FreeSlipWall);
  // eq. 2.27: rho = p M / (R T)
  EXPECT_NEAR(m.gas.initialPressure * m.gas.densityPerPressure(), 101325 * 0.0288 / (8.314462618 * 293.15), 1e-15);
}

TEST(CompileGas, NoGasTableOrZeroPressureIsVacuum) {
  EXPECT_FALSE(compile("").gas.enabled);
  EXPECT_FALSE(compile("[gas]\npressure = 0\n").gas.enabled);
  EXPECT_FALSE(compile("[gas]\nenabled = false\n").gas.enabled);
}

TEST(CompileGas, ReadsEveryKey) {
  const Model m = compile(
      "[gas]\npressure = 1013.25\nviscosity = 1.8e-3\nmolar_mass = 4e-3\ntemperature = 300\ncells = [5, 2, 10]\n"
      "time_step = 5e-6\nclosure = \"beetstra\"\ntolerance = 1e-10\nmax_iterations = 30\n"
      "boundary.bottom = \"inflow\"\nboundary.bottom_velocity = 0.2\nboundary.top = \"pressure\"\n"
      "boundary.top_pressure = 1000\nboundary.left = \"no-slip\"\n");
  EXPECT_EQ(m.gas.cells[1], 2);
  EXPECT_FALSE(m.gas.twoDimensional());
  EXPECT_DOUBLE_EQ(m.gas.cellSize[2], 8.25e-4);
  EXPECT_EQ(m.gas.closure, DragClosure::Beetstra);
  EXPECT_EQ(m.gas.boundary[kBottom].type, GasBoundary::Inflow);
  EXPECT_DOUBLE_EQ(m.gas.boundary[kBottom].inflowVelocity, 0.2);
  EXPECT_EQ(m.gas.boundary[kTop].type, GasBoundary::Pressure);
  EXPECT_DOUBLE_EQ(m.gas.boundary[kTop].pressure, 1000);
  EXPECT_EQ(m.gas.boundary[kLeft].type, GasBoundary::NoSlipWall);
  EXPECT_EQ(m.gas.maxPressureIterations, 30);
  EXPECT_DOUBLE_EQ(m.gas.timeStep, 5e-6);
}

TEST(CompileGas, RejectsBadValues) {
  EXPECT_THROW(compile("[gas]\nviscosity = -1\n"), SceneError);
  EXPECT_THROW(compile("[gas]\ncells = [2.5, 1, 3]\n"), SceneError);
  EXPECT_THROW(compile("[gas]\ncells = [0, 1, 3]\n"), SceneError);
  EXPECT_THROW(compile("[gas]\nclosure = \"stokes\"\n"), SceneError);
  EXPECT_THROW(compile("[gas]\nboundary.top = \"open\"\n"), SceneError);
  EXPECT_THROW(compile("[gas]\nboundary.top_velocity = 1\n"), SceneError);       // not an inflow face
  EXPECT_THROW(compile("[gas]\nboundary.front = \"pressure\"\n"), SceneError);   // open face of a 2-D gas
  EXPECT_THROW(compile("[gas]\ntime_step = 0\n"), SceneError);
  EXPECT_THROW(compile("[gas]\nunknown_key = 1\n"), SceneError);
}
