// Tests render/renderer.cpp on an OSMesa context: pixels of known particles, the plate moving
// with the vibration, and determinism of a frame.
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "render/gl_context.h"
#include "sim/vibration.h"

namespace vibrobed::render {
namespace {

constexpr int kWidth = 320, kHeight = 240;

struct Scene {
  sim::Model model;
  sim::State state;
  Scene() {
    model.box.size = {4e-3, 2e-3, 6e-3};
    model.vibration = {0.5e-3, 50, 0};
    model.species.resize(2);
    model.species[0].color = {1.0f, 0.0f, 0.0f};
    model.species[1].color = {0.0f, 0.0f, 1.0f};
    model.nSpecies = 2;
    model.planes = {{{0, 0, 1}, 0, "z-"}};
    state.nParticles = 2;
    state.position = {{1e-3, 1e-3, 2e-3}, {3e-3, 1e-3, 4e-3}};
    state.velocity.assign(2, {});
    state.radius = {0.3e-3, 0.3e-3};
    state.species = {0, 1};
    state.invMass = {1, 1};
  }
};

struct Gl {
  OsmesaContext context{kWidth, kHeight};
  Renderer renderer;
  RgbaImage render(const DrawList& list, const Camera& camera = {}) {
    renderer.draw(list, camera, kWidth, kHeight);
    return context.read();
  }
};

std::array<float, 2> pixelOf(const Renderer& r, double x, double y, double z) {
  return projectToPixel(r.lastMatrices(), {float(x), float(y), float(z)}, kWidth, kHeight);
}

// first row from the bottom (in column x) whose colour is the plate's
int plateTopRow(const RgbaImage& image, int x) {
  int top = -1;
  for (int y = image.height - 1; y >= 0; --y) {
    const std::uint8_t* p = image.at(x, y);
    const bool plate = std::abs(p[0] - 77) < 12 && std::abs(p[1] - 82) < 12 && std::abs(p[2] - 92) < 12;
    if (plate) top = y;
    else if (top >= 0) break;
  }
  return top;
}

TEST(RendererTest, ParticlesAtTheExpectedPixelsAndColours) {
  Gl gl;
  Scene s;
  const DrawList list = buildDrawList(s.model, s.state, {});
  const RgbaImage image = gl.render(list);
  const double boxZ = list.boxZ;
  const auto red = pixelOf(gl.renderer, 1e-3, 1e-3, 2e-3 + boxZ);
  const auto blue = pixelOf(gl.renderer, 3e-3, 1e-3, 4e-3 + boxZ);
  // the front view is centred: x = 1 mm and 3 mm lie symmetric about the middle column
  EXPECT_NEAR(red[0] + blue[0], kWidth, 1.0);
  EXPECT_LT(blue[1], red[1]);  // higher particle, smaller row
  const std::uint8_t* r = image.at(int(red[0]), int(red[1]));
  EXPECT_GT(r[0], 200);
  EXPECT_LT(r[1], 110);
  EXPECT_LT(r[2], 110);
  const std::uint8_t* b = image.at(int(blue[0]), int(blue[1]));
  EXPECT_GT(b[2], 200);
  EXPECT_LT(b[0], 110);
  // the disc has the projected radius: inside at 0.8 R, background at 1.2 R
  const float pixelsPerMetre = (red[1] - pixelOf(gl.renderer, 1e-3, 1e-3, 3e-3 + boxZ)[1]) / 1e-3f;
  const float R = 0.3e-3f * pixelsPerMetre;
  const std::uint8_t* rim = image.at(int(red[0] + 0.8f * R), int(red[1]));  // lit less, still red
  EXPECT_GT(rim[0], 80);
  EXPECT_LT(rim[1], rim[0] / 3);
  const std::uint8_t* outside = image.at(int(red[0] + 1.2f * R + 1), int(red[1]));
  EXPECT_GT(outside[1], 200);  // light background
  const std::uint8_t* corner = image.at(2, 2);
  EXPECT_GT(corner[0], 230);
  EXPECT_GT(corner[1], 230);
  if (const char* dir = std::getenv("VIBROBED_RENDER_TEST_DIR")) writePng(std::string(dir) + "/particles.png", image);
}

TEST(RendererTest, PlateEdgeMovesWithTheVibration) {
  Gl gl;
  Scene s;
  const sim::Vibration& v = s.model.vibration;
  s.state.time = 0.25 / v.frequency;  // top: z = 2 A
  const RgbaImage top = gl.render(buildDrawList(s.model, s.state, {}));
  const float topRow = pixelOf(gl.renderer, 2e-3, 1e-3, sim::boxMotionAt(v, s.state.time).z)[1];
  s.state.time = 0.75 / v.frequency;  // bottom: z = 0
  const RgbaImage bottom = gl.render(buildDrawList(s.model, s.state, {}));
  const float bottomRow = pixelOf(gl.renderer, 2e-3, 1e-3, 0)[1];
  const float expected = bottomRow - topRow;  // 2 A in pixels
  ASSERT_GT(expected, 10);
  const int column = kWidth / 2;
  const int a = plateTopRow(top, column), b = plateTopRow(bottom, column);
  ASSERT_GE(a, 0);
  ASSERT_GE(b, 0);
  EXPECT_NEAR(b - a, expected, 1.5);
  EXPECT_NEAR(a, topRow, 1.5);
}

TEST(RendererTest, SameFrameTwiceIsIdentical) {
  Gl gl;
  Scene s;
  ViewOptions view;
  view.color = ColorMode::Height;
  const DrawList list = buildDrawList(s.model, s.state, view);
  const RgbaImage first = gl.render(list);
  const RgbaImage second = gl.render(list);
  EXPECT_EQ(first.pixels, second.pixels);
}

TEST(RendererTest, OrbitCameraAndGasPassesDraw) {
  Gl gl;
  Scene s;
  GasGrid grid;
  grid.nx = 4, grid.ny = 2, grid.nz = 6;
  grid.cellSize = {1e-3, 1e-3, 1e-3};
  std::vector<double> eps(grid.cells(), 0.5);
  std::vector<sim::Vec3> u(grid.cells(), {0.0, 0.0, 1.0});
  for (int c = 0; c < grid.cells(); ++c) eps[c] = 0.4 + 0.01 * c;
  grid.voidFraction = &eps;
  grid.velocity = &u;
  ViewOptions view;
  view.gasArrows = true;
  view.field = FieldQuantity::VoidFraction;
  view.arrowScale = 0.5e-3;
  const DrawList list = buildDrawList(s.model, s.state, view, &grid);
  const RgbaImage front = gl.render(list);
  // the underlay covers the box region: the pixel between the particles is not background
  const auto mid = pixelOf(gl.renderer, 2e-3, 1e-3, 1e-3 + list.boxZ);
  const std::uint8_t* m = front.at(int(mid[0]), int(mid[1]));
  EXPECT_FALSE(m[0] > 230 && m[1] > 230 && m[2] > 230);
  Camera orbit;
  orbit.mode = CameraMode::Orbit;
  const RgbaImage persp = gl.render(list, orbit);
  size_t red = 0;
  for (size_t p = 0; p < persp.pixels.size(); p += 4)
    red += persp.pixels[p] > 200 && persp.pixels[p + 1] < 110 && persp.pixels[p + 2] < 110;
  EXPECT_GT(red, 20u);
  if (const char* dir = std::getenv("VIBROBED_RENDER_TEST_DIR")) {
    writePng(std::string(dir) + "/gas_front.png", front);
    writePng(std::string(dir) + "/gas_orbit.png", persp);
  }
}

}  // namespace
}  // namespace vibrobed::render
