// Tests render/draw_list.cpp and render/colormap.cpp without GL: counts, lab frame, colours.
#include "render/draw_list.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/vibration.h"

namespace vibrobed::render {
namespace {

using sim::Vec3;

// a 4 x 2 x 6 mm box vibrating at 50 Hz, two species, three mobile particles and one glued
struct Fixture {
  sim::Model model;
  sim::State state;
  Fixture() {
    model.box.size = {4e-3, 2e-3, 6e-3};
    model.vibration = {0.5e-3, 50, 0};
    model.species.resize(2);
    model.species[0].color = {1.0f, 0.0f, 0.0f};
    model.species[1].color = {0.0f, 0.0f, 1.0f};
    model.nSpecies = 2;
    model.planes = {{{0, 0, 1}, 0, "z-"}, {{1, 0, 0}, 0, "x-"}, {{-1, 0, 0}, -4e-3, "x+"}};
    state.nParticles = 4;
    state.position = {{1e-3, 1e-3, 1e-3}, {2e-3, 1e-3, 2e-3}, {3e-3, 0.5e-3, 3e-3}, {2e-3, 1e-3, 0.1e-3}};
    state.velocity = {{0, 0, 0.1}, {0.3, 0, -0.4}, {0, 0, 0}, {0, 0, 0}};
    state.radius = {1e-4, 1e-4, 2e-4, 1e-4};
    state.species = {0, 1, 0, 1};
    state.invMass = {1, 1, 1, 0};
    state.time = 0.005;  // a quarter period: the box is at its top, z = 2 A
  }
};

TEST(DrawListTest, OneInstancePerParticle) {
  Fixture f;
  const DrawList list = buildDrawList(f.model, f.state, {});
  EXPECT_EQ(list.particles(), 4u);
  EXPECT_EQ(list.center.size(), 12u);
  EXPECT_EQ(list.color.size(), 12u);
  EXPECT_FLOAT_EQ(list.radius[2], 2e-4f);
  EXPECT_EQ(list.lines.size(), 12u * 2 * 3);          // the box edges
  EXPECT_EQ(list.wallTriangles.size(), 12u * 3 * 3);  // the plate block; x- and x+ are box faces
  EXPECT_TRUE(list.arrowBase.empty());
  EXPECT_EQ(list.field.width, 0);
}

TEST(DrawListTest, LabFrameAddsBoxHeightToParticlesAndPlate) {
  Fixture f;
  const double boxZ = sim::boxMotionAt(f.model.vibration, f.state.time).z;
  ASSERT_NEAR(boxZ, 1e-3, 1e-12);
  const DrawList list = buildDrawList(f.model, f.state, {});
  EXPECT_NEAR(list.boxZ, boxZ, 1e-15);
  for (int i = 0; i < 4; ++i) {
    EXPECT_FLOAT_EQ(list.center[3 * i + 0], float(f.state.position[i].x));
    EXPECT_FLOAT_EQ(list.center[3 * i + 2], float(f.state.position[i].z + boxZ)) << i;  // glued one too
  }
  float plateTop = -1;
  for (size_t v = 2; v < list.wallTriangles.size(); v += 3) plateTop = std::max(plateTop, list.wallTriangles[v]);
  EXPECT_FLOAT_EQ(plateTop, float(boxZ));
  f.state.time = 0.015;  // three quarters: the box at its bottom, z = 0
  const DrawList low = buildDrawList(f.model, f.state, {});
  EXPECT_NEAR(low.center[2], 1e-3f, 1e-9);
  EXPECT_FLOAT_EQ(low.boundsHi[2], list.boundsHi[2]);  // the framing does not follow the box
}

TEST(DrawListTest, SpeciesColours) {
  Fixture f;
  const DrawList list = buildDrawList(f.model, f.state, {});
  EXPECT_FLOAT_EQ(list.color[0], 1.0f);
  EXPECT_FLOAT_EQ(list.color[5], 1.0f);  // particle 1 is blue
  EXPECT_FALSE(list.legend.visible);
}

TEST(DrawListTest, QuantityColoursThroughTheColormap) {
  Fixture f;
  ViewOptions view;
  view.color = ColorMode::Speed;
  const DrawList list = buildDrawList(f.model, f.state, view);
  ASSERT_TRUE(list.legend.visible);
  EXPECT_DOUBLE_EQ(list.legend.lo, 0);
  EXPECT_DOUBLE_EQ(list.legend.hi, 0.5);  // |(0.3, 0, -0.4)|; the glued particle is not counted
  const Rgb top = colormap(Colormap::Viridis, 1), mid = colormap(Colormap::Viridis, 0.2);
  for (int k = 0; k < 3; ++k) {
    EXPECT_FLOAT_EQ(list.color[3 + k], top[k]);
    EXPECT_FLOAT_EQ(list.color[k], mid[k]);  // speed 0.1 of 0.5
  }
  view.color = ColorMode::VerticalVelocity;
  const DrawList vz = buildDrawList(f.model, f.state, view);
  EXPECT_DOUBLE_EQ(vz.legend.lo, -0.4);
  EXPECT_DOUBLE_EQ(vz.legend.hi, 0.4);
  const Rgb neutral = colormap(Colormap::CoolWarm, 0.5);
  EXPECT_FLOAT_EQ(vz.color[6 + 0], neutral[0]);  // v_z = 0 is the middle of the diverging map
  view.color = ColorMode::Height;
  view.autoRange = false;
  view.rangeLo = 0;
  view.rangeHi = 4e-3;
  const DrawList h = buildDrawList(f.model, f.state, view);
  const Rgb q = colormap(Colormap::Viridis, 0.75);
  EXPECT_FLOAT_EQ(h.color[6 + 1], q[1]);  // z = 3 mm of 4 mm
}

TEST(DrawListTest, ColormapEndpointsAndClamping) {
  const Rgb lo = colormap(Colormap::Viridis, 0), hi = colormap(Colormap::Viridis, 1);
  EXPECT_NEAR(lo[0], 0.267f, 1e-6);
  EXPECT_NEAR(hi[1], 0.906f, 1e-6);
  EXPECT_EQ(colormap(Colormap::Viridis, -3), lo);
  EXPECT_EQ(colormap(Colormap::Viridis, 7), hi);
  EXPECT_EQ(colormap(Colormap::Viridis, NAN), lo);
  const Rgb mid = colormap(Colormap::CoolWarm, 0.5);
  EXPECT_NEAR(mid[0], 0.865f, 1e-6);
  const Rgb quarter = colormap(Colormap::Viridis, 1.0 / 16);  // halfway between the first two points
  EXPECT_NEAR(quarter[1], 0.5f * (0.005f + 0.141f), 1e-6);
}

TEST(DrawListTest, ClipPlaneKeepsOneSide) {
  Fixture f;
  ViewOptions view;
  view.clip = true;
  view.clipNormal = {0, 1, 0};
  view.clipOffset = 0.8e-3;
  EXPECT_EQ(buildDrawList(f.model, f.state, view).particles(), 3u);  // particle 2 is at y = 0.5 mm
}

TEST(DrawListTest, ExtraPlaneBecomesAPolygon) {
  Fixture f;
  f.model.planes.push_back({{0, 0, -1}, -5e-3, "lid"});  // z <= 5 mm: a horizontal rectangle
  const DrawList list = buildDrawList(f.model, f.state, {});
  const size_t extra = list.wallTriangles.size() / 9 - 12;
  EXPECT_EQ(extra, 4u);  // fan of the four corners
  EXPECT_FLOAT_EQ(list.wallTriangles.back(), float(5e-3 + list.boxZ));
}

TEST(DrawListTest, GasArrowsAndFieldFromAGrid) {
  Fixture f;
  GasGrid grid;
  grid.nx = 4, grid.ny = 2, grid.nz = 6;
  grid.cellSize = {1e-3, 1e-3, 1e-3};
  std::vector<double> eps(grid.cells()), p(grid.cells());
  std::vector<Vec3> u(grid.cells());
  for (int k = 0; k < grid.nz; ++k)
    for (int j = 0; j < grid.ny; ++j)
      for (int i = 0; i < grid.nx; ++i) {
        const int c = i + grid.nx * (j + grid.ny * k);
        eps[c] = 0.4 + 0.1 * k;  // 0.4 at the bottom .. 0.9 at the top
        p[c] = 1e5 + j;          // y average 1e5 + 0.5
        u[c] = {0, 0, 0.01 * (i + 1)};
      }
  grid.voidFraction = &eps;
  grid.pressure = &p;
  grid.velocity = &u;
  ViewOptions view;
  view.gasArrows = true;
  view.arrowScale = 0.1;
  view.arrowStride = 2;
  view.field = FieldQuantity::VoidFraction;
  const DrawList list = buildDrawList(f.model, f.state, view, &grid);
  EXPECT_EQ(list.arrowBase.size() / 3, 2u * 3u);  // i = 1, 3 and k = 1, 3, 5
  EXPECT_FLOAT_EQ(list.arrowBase[0], 1.5e-3f);
  EXPECT_FLOAT_EQ(list.arrowBase[2], float(1.5e-3 + list.boxZ));
  EXPECT_FLOAT_EQ(list.arrowVector[2], 0.1f * 0.02f);
  ASSERT_EQ(list.field.width, 4);
  ASSERT_EQ(list.field.height, 6);
  EXPECT_DOUBLE_EQ(list.fieldLegend.lo, 0.4);
  EXPECT_DOUBLE_EQ(list.fieldLegend.hi, 0.9);
  const Rgb top = colormap(Colormap::Viridis, 1);
  EXPECT_EQ(list.field.rgba[(5 * 4) * 4 + 1], std::uint8_t(std::lround(top[1] * 255)));
  EXPECT_FLOAT_EQ(list.field.lower[2], float(list.boxZ));
  EXPECT_FLOAT_EQ(list.field.upper[2], float(6e-3 + list.boxZ));
  view.field = FieldQuantity::Pressure;
  view.fieldSlice = -1;
  const DrawList pressure = buildDrawList(f.model, f.state, view, &grid);
  EXPECT_DOUBLE_EQ(pressure.fieldLegend.lo, 1e5 + 0.5);
}

// lab-frame walls that move relative to each other (sim/particle_frame.h): in a piston scene the
// side walls and the top are fixed in the lab and only the bottom plate moves
TEST(DrawListTest, PistonColumnStaysFixedInTheLabWhileThePlateMoves) {
  Fixture f;
  f.model.planes.push_back({{0, 0, -1}, -6e-3, "z+"});
  for (sim::Plane& p : f.model.planes) p.motion = p.name == "z-" ? 0.0 : -1.0;
  f.model.movingPlanes = true;
  f.model.sideWallMotion = f.model.topWallMotion = -1;
  const double A = 0.5e-3;
  auto plateTop = [](const DrawList& l) {
    float top = -1;
    for (size_t v = 2; v < l.wallTriangles.size(); v += 3) top = std::max(top, l.wallTriangles[v]);
    return top;
  };
  auto edgeRange = [](const DrawList& l, float& lo, float& hi) {
    lo = 1e9f, hi = -1e9f;
    for (size_t v = 2; v < l.lines.size(); v += 3) lo = std::min(lo, l.lines[v]), hi = std::max(hi, l.lines[v]);
  };
  f.state.time = 0.005;  // piston at its top, z_box = 2 A
  const DrawList up = buildDrawList(f.model, f.state, {});
  f.state.time = 0.015;  // at its bottom, z_box = 0
  const DrawList down = buildDrawList(f.model, f.state, {});
  float loUp, hiUp, loDown, hiDown;
  edgeRange(up, loUp, hiUp);
  edgeRange(down, loDown, hiDown);
  std::printf("piston: outline z = [%.4g, %.4g] m (up) / [%.4g, %.4g] m (down), plate top %.4g / %.4g m\n", loUp, hiUp,
              loDown, hiDown, plateTop(up), plateTop(down));
  ASSERT_EQ(up.lines.size(), down.lines.size());
  for (size_t v = 0; v < up.lines.size(); ++v) EXPECT_NEAR(up.lines[v], down.lines[v], 1e-9) << v;  // the column is fixed
  EXPECT_NEAR(loUp, 0.0, 1e-9);            // from the piston's lowest position
  EXPECT_NEAR(hiUp, 6e-3 + A, 1e-9);       // to the top, fixed at L_z + A in the lab
  EXPECT_NEAR(plateTop(up), 2 * A, 1e-9);  // the plate moves
  EXPECT_NEAR(plateTop(down), 0.0, 1e-9);
  EXPECT_NEAR(up.center[2], float(f.state.position[0].z + 2 * A), 1e-9);
}

TEST(DrawListTest, LidMovingOverAFixedBottomIsDrawnAsASecondPlate) {
  Fixture f;
  f.model.planes.push_back({{0, 0, -1}, -6e-3, "z+", 1.0});
  f.model.movingPlanes = f.model.frameFixed = true;
  f.model.topWallMotion = 1;
  const double A = 0.5e-3;
  auto highest = [](const DrawList& l) {
    float top = -1;
    for (size_t v = 2; v < l.wallTriangles.size(); v += 3) top = std::max(top, l.wallTriangles[v]);
    return top;
  };
  f.state.time = 0.005;
  const DrawList up = buildDrawList(f.model, f.state, {});
  f.state.time = 0.015;
  const DrawList down = buildDrawList(f.model, f.state, {});
  const double t = kPlateThicknessFraction * 6e-3;
  std::printf("lid over a fixed bottom: lid slab top %.5g / %.5g m, particle 0 at z %.4g / %.4g m\n", highest(up),
              highest(down), up.center[2], down.center[2]);
  EXPECT_NEAR(up.boxZ, A, 1e-15);  // the particle frame rests at z = A
  EXPECT_NEAR(down.boxZ, A, 1e-15);
  EXPECT_NEAR(highest(up), A + 6e-3 + A + t, 1e-8);
  EXPECT_NEAR(highest(down), A + 6e-3 - A + t, 1e-8);
  EXPECT_FLOAT_EQ(up.center[2], down.center[2]);
}

}  // namespace
}  // namespace vibrobed::render
