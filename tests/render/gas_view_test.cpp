// Tests render/gas_view.cpp and the lab-frame cell overlay of render/draw_list.cpp (thesis §2.3):
// the fixed grid's origin in the box frame, the cut and wall cells and the plates, without GL.
#include "render/gas_view.h"

#include <gtest/gtest.h>

#include "sim/coupling/drag.h"
#include "sim/gas/compile_gas.h"
#include "sim/scene/scene.h"

namespace vibrobed::render {
namespace {

TEST(GasViewTest, LabFrameOverlayShowsCutAndWallCells) {
  sim::Model m;
  m.box.size = {8.25e-3, 6.5e-4, 8.25e-3};
  m.vibration = {0.9e-3, 55, 0};
  const sim::Scene scene = sim::parseScene("[gas]\nframe = \"lab\"\ncells = [25, 1, 25]\n");
  sim::SceneReader reader(scene);
  sim::compileGas(reader, m);
  sim::State s;
  s.time = 1.0 / (4 * 55);  // a quarter period: the box at its top, z = 2A = 1.8 mm
  sim::initGasState(m, s);
  GasView view;
  const GasGrid* g = view.update(m, s);
  ASSERT_NE(g, nullptr);
  // the lab grid starts at z = 0, which is 2A below the box bottom
  EXPECT_NEAR(g->origin.z, -1.8e-3, 1e-12);
  EXPECT_NEAR(g->plateBottom, 0.0, 1e-12);
  EXPECT_NEAR(g->plateTop, 8.25e-3, 1e-12);
  // plate at 1.8 mm = 4.48 cells of 0.402 mm: layers 0-3 are wall cells, layer 4 is cut; the top
  // plate is at the grid top, so no layer is cut there
  ViewOptions options;
  options.walls = false;
  options.gasCells = true;
  const DrawList list = buildDrawList(m, s, options, g);
  const size_t lines = list.lines.size() / 6;
  EXPECT_EQ(lines, 4u * 25 * 2 + 25 * 4 + 2);
  // drawn in the lab frame: the lowest wall-cell cross starts at lab z = 0
  double zMin = 1e9;
  for (size_t v = 2; v < list.lines.size(); v += 3) zMin = std::min<double>(zMin, list.lines[v]);
  EXPECT_NEAR(zMin, 0.0, 1e-6);
  // the overlay is off by default and absent in the box frame
  EXPECT_EQ(buildDrawList(m, s, ViewOptions{}, g).lines.size(), 12u * 6);
}

}  // namespace
}  // namespace vibrobed::render
