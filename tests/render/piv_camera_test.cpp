// Tests render/piv_camera.cpp: tracer fraction from the id, the pixel mapping of a rendered bead,
// and PIV on two rendered images of a rigidly shifted bed against the particle-average field.
#include "render/piv_camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/analysis/piv.h"
#include "support/fixture.h"

namespace vibrobed::render {
namespace {

const char* kBed = R"(
[box]
size = [40e-3, 7.5e-3, 30e-3]
[[species]]
name = "red"
radius = 1.25e-3
count = 300
color = [0.85, 0.3, 0.25]
[contact]
normal_stiffness = 20000
[vibration]
frequency = 30
gamma = 9
)";

TEST(PivCameraTest, DarkTracerFractionFromTheId) {
  int dark = 0;
  for (int id = 0; id < 20000; ++id) dark += isDarkTracer(id, 0.25f);
  EXPECT_NEAR(dark / 20000.0, 0.25, 0.01);
  EXPECT_EQ(isDarkTracer(17, 0.25f), isDarkTracer(17, 0.25f));
  for (int id = 0; id < 100; ++id) EXPECT_FALSE(isDarkTracer(id, 0.0f));
}

TEST(PivCameraTest, ImageSizeAndMappingFollowThePixelsPerDiameter) {
  sim::Compiled c = test::compileInline(kBed);
  const PivCamera camera = makePivCamera(c.model, {8, false, 0.25f});
  EXPECT_EQ(camera.mapping.width, 128);  // 40 mm at 8 px per 2.5 mm
  EXPECT_EQ(camera.mapping.height, 96);
  EXPECT_NEAR(camera.mapping.pixelX(0), -0.5, 1e-9);
  EXPECT_NEAR(camera.mapping.pixelY(0), 95.5, 1e-9);
  const PivCamera lab = makePivCamera(c.model, {8, true, 0.25f});
  EXPECT_GT(lab.mapping.height, camera.mapping.height);
}

TEST(PivCameraTest, RenderedBeadSitsAtItsMappedPixel) {
  sim::Compiled c = test::compileInline(kBed);
  sim::State& s = c.state;
  s.nParticles = 1;
  for (auto* v : {&s.position, &s.velocity}) v->resize(1);
  s.radius.resize(1), s.invMass.resize(1), s.species.resize(1), s.id.resize(1);
  s.position[0] = {12.3e-3, 1.25e-3, 17.9e-3};
  PivImager imager(c.model, {8, false, 0.0f});
  const sim::GreyImage image = imager.render(c.model, s);
  double sx = 0, sy = 0, sw = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (image.at(x, y) > 20) sx += x, sy += y, sw += 1;
  ASSERT_GT(sw, 30);  // about pi 4^2 = 50 pixels
  const sim::PixelMapping& m = imager.camera().mapping;
  EXPECT_NEAR(sx / sw, m.pixelX(12.3e-3), 0.3);
  EXPECT_NEAR(sy / sw, m.pixelY(17.9e-3), 0.3);
  EXPECT_LT(image.at(2, 2), 15);  // dark background
}

TEST(PivCameraTest, PivOfARigidlyShiftedBedMatchesTheParticleField) {
  sim::Compiled c = test::compileInline(kBed);
  PivImager imager(c.model, {8, false, 0.25f});
  const sim::PixelMapping& m = imager.camera().mapping;
  const sim::GreyImage a = imager.render(c.model, c.state);
  const sim::ParticleSnapshot before = sim::takeSnapshot(c.state);
  const double sx = 0.37, sz = 0.61;  // [px]
  for (int i = 0; i < c.state.nParticles; ++i)
    c.state.position[i] += sim::Vec3{sx / m.pixelsPerMeter, 0, sz / m.pixelsPerMeter};
  c.state.time += 1.0 / 30;
  const sim::GreyImage b = imager.render(c.model, c.state);
  const sim::ParticleSnapshot after = sim::takeSnapshot(c.state);
  sim::PivOptions o;
  const sim::PivField piv = sim::computePiv(a, b, o);
  const sim::PivField grid = sim::pivWindowGrid(a.width, a.height, o);
  const sim::VelocityGrid field = sim::particleField(c.model, before, after, m, grid, sim::ParticleLayer::Front);
  // the windows inside the packed bed of image A: at least 8 front-layer particles there
  const sim::VelocityGrid bedOfA = sim::particleField(c.model, before, after, m, grid, sim::ParticleLayer::Front,
                                                      false, sim::WindowChoice::AtFirst);
  const sim::VelocityGrid image = sim::pivVelocity(piv, m, 1.0 / 30);
  double sum = 0, meanX = 0, meanZ = 0;
  int n = 0;
  const double v = 1.0 / (m.pixelsPerMeter / 30);  // [m/s] per px per cycle
  for (size_t k = 0; k < piv.size(); ++k) {
    if (!field.valid[k] || bedOfA.weight[k] < 8) continue;
    EXPECT_NEAR(field.vx[k] / v, sx, 1e-6);
    EXPECT_NEAR(field.vz[k] / v, sz, 1e-6);
    sum += std::pow(image.vx[k] / v - sx, 2) + std::pow(image.vz[k] / v - sz, 2);
    meanX += image.vx[k] / v, meanZ += image.vz[k] / v;
    ++n;
  }
  ASSERT_GT(n, 20);
  const double rms = std::sqrt(sum / n);
  std::printf("rigid shift (%.2f, %.2f) px of rendered beads (8 px): PIV mean (%.3f, %.3f) px, RMS error %.4f px over %d windows\n", sx,
              sz, meanX / n, meanZ / n, rms, n);
  EXPECT_LT(rms, 0.1);
}


// The spheres are lit from the upper left (render/particle_pass.cpp), so the correlation peak of a
// rendered bed is tilted along that diagonal, and the 3-point fits along the row and column through
// the integer peak read a vertical shift partly as a horizontal one (and the reverse): on the V3 bed
// a convection of 0.07 px per cycle upwards shows as a false v_x. The 2-D fit (PeakFit::Gaussian2D)
// has the cross term of the peak.
TEST(PivCameraTest, TwoDimensionalFitRemovesTheCrossTalkOfLitSpheres) {
  const double shifts[2][2] = {{0.0, 0.2}, {0.2, 0.0}};  // [px] (x, z)
  for (const double* shift : shifts) {
    sim::Compiled c = test::compileInline(kBed);
    PivImager imager(c.model, {8, false, 0.25f});
    const sim::PixelMapping& m = imager.camera().mapping;
    const sim::GreyImage a = imager.render(c.model, c.state);
    const sim::ParticleSnapshot before = sim::takeSnapshot(c.state);
    for (int i = 0; i < c.state.nParticles; ++i)
      c.state.position[i] += sim::Vec3{shift[0] / m.pixelsPerMeter, 0, shift[1] / m.pixelsPerMeter};
    c.state.time += 1.0 / 30;
    const sim::GreyImage b = imager.render(c.model, c.state);
    double cross[2] = {0, 0};
    for (int fit = 0; fit < 2; ++fit) {
      sim::PivOptions o;
      o.peakFit = fit ? sim::PeakFit::Gaussian2D : sim::PeakFit::Gaussian;
      const sim::PivField piv = sim::computePiv(a, b, o);
      const sim::VelocityGrid field = sim::particleField(c.model, before, sim::takeSnapshot(c.state), m,
                                                         sim::pivWindowGrid(a.width, a.height, o), sim::ParticleLayer::Front);
      int n = 0;
      for (size_t k = 0; k < piv.size(); ++k) {
        if (!field.valid[k] || field.weight[k] < 8) continue;  // inside the packed bed
        cross[fit] += shift[0] == 0 ? piv.dx[k] : -piv.dy[k], ++n;  // the component that did not move (z up)
      }
      ASSERT_GT(n, 20);
      cross[fit] /= n;
    }
    std::printf("rendered beads shifted (%.2f, %.2f) px: the other component reads %+.4f px (3-point fits), %+.4f px (2-D fit)\n",
                shift[0], shift[1], cross[0], cross[1]);
    EXPECT_LT(std::abs(cross[1]), 0.005);
  }
}

// The correlation peak of rendered sphere images is cone-like, not Gaussian, so the 3-point fit
// pulls small sub-pixel shifts towards zero: with integer window shifts PIV reads ~13 % short at
// 0.05-0.2 px (the convection per cycle of a V3 bed). Iterated window deformation drives the
// residual to zero, where the fit is unbiased. The self-centred centroid with the plain integer
// shift, which assumes no peak shape, reads within 3 % (ratio 0.971-0.983 measured; checked at 4 %).
TEST(PivCameraTest, SmallShiftsOfRenderedBedsNeedIteratedDeformation) {
  struct Setting {
    sim::WindowShift shift;
    int passes;
    double tolerance;  // on the ratio PIV / true shift; < 0: only printed
    sim::PeakFit fit = sim::PeakFit::Gaussian;
  };
  for (const Setting& setting : {Setting{sim::WindowShift::Integer, 2, -1}, Setting{sim::WindowShift::Deform, 4, 0.02},
                                 Setting{sim::WindowShift::Integer, 2, 0.04, sim::PeakFit::Centroid}}) {
    for (double sx : {0.05, 0.2, 0.5}) {
      sim::Compiled c = test::compileInline(kBed);
      PivImager imager(c.model, {8, false, 0.25f});
      const sim::PixelMapping& m = imager.camera().mapping;
      const sim::GreyImage a = imager.render(c.model, c.state);
      const sim::ParticleSnapshot before = sim::takeSnapshot(c.state);
      for (int i = 0; i < c.state.nParticles; ++i) c.state.position[i] += sim::Vec3{sx / m.pixelsPerMeter, 0, 0};
      c.state.time += 1.0 / 30;
      const sim::GreyImage b = imager.render(c.model, c.state);
      sim::PivOptions o;
      o.windowShift = setting.shift;
      o.passes = setting.passes;
      o.peakFit = setting.fit;
      const sim::PivField piv = sim::computePiv(a, b, o);
      const sim::VelocityGrid field = sim::particleField(c.model, before, sim::takeSnapshot(c.state), m,
                                                         sim::pivWindowGrid(a.width, a.height, o), sim::ParticleLayer::Front);
      double mx = 0, mz = 0;
      int n = 0;
      for (size_t k = 0; k < piv.size(); ++k) {
        if (!field.valid[k] || field.weight[k] < 8) continue;  // inside the packed bed
        mx += piv.dx[k], mz += piv.dy[k], ++n;
      }
      ASSERT_GT(n, 20);
      const double ratio = mx / n / sx;
      std::printf("rendered beads shifted %.2f px: %s, %d passes, %s: PIV %.4f px (ratio %.3f), cross %.4f px\n", sx,
                  setting.shift == sim::WindowShift::Integer ? "integer" : "deform", setting.passes,
                  setting.fit == sim::PeakFit::Centroid ? "centroid" : "Gaussian fit", mx / n, ratio, mz / n);
      if (setting.tolerance > 0) {
        EXPECT_NEAR(ratio, 1.0, setting.tolerance) << sx;
        EXPECT_LT(std::abs(mz / n), 0.01) << sx;
      }
    }
  }
}

}  // namespace
}  // namespace vibrobed::render
