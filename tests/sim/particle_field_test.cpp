// Tests sim/analysis/particle_field.cpp: the window grid equals computePiv's, eqs. 3.4-3.5 for a
// uniform displacement, the front-layer selection, the solids flux, time averaging, the halfway
// placement (no false flow from jiggling particles), the visible layer, the split-half noise and
// the jackknife error of the spatial RMS.
#include "sim/analysis/particle_field.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

namespace vibrobed::sim {
namespace {

struct Bed {
  Model model;
  State state;
  PixelMapping mapping{1000, 0, 0.1, 100, 100};  // 1 px = 1 mm, 100 x 100 mm
  Bed() {
    model.box.size = {0.1, 0.01, 0.1};
    for (int i = 0; i < 400; ++i) {  // a 20 x 20 lattice in x-z, alternately front and back
      state.position.push_back({0.0025 + 0.005 * (i % 20), i % 2 ? 0.001 : 0.008, 0.0025 + 0.005 * (i / 20)});
      state.radius.push_back(0.001);
      state.invMass.push_back(1);
      state.id.push_back(i);
    }
    state.nParticles = 400;
  }
};

TEST(ParticleFieldTest, WindowGridEqualsThePivGrid) {
  PivOptions o;
  const GreyImage a(100, 80);
  const PivField piv = computePiv(a, a, o);
  const PivField grid = pivWindowGrid(100, 80, o);
  EXPECT_EQ(grid.nx, piv.nx);
  EXPECT_EQ(grid.ny, piv.ny);
  EXPECT_EQ(grid.originX, piv.originX);
  EXPECT_EQ(grid.originY, piv.originY);
  EXPECT_EQ(grid.step, piv.step);
}

TEST(ParticleFieldTest, UniformDisplacementFrontLayerAndFlux) {
  Bed b;
  const ParticleSnapshot a = takeSnapshot(b.state);
  for (Vec3& p : b.state.position) p += Vec3{0.001, 0, -0.002};
  b.state.time = 0.04;
  const ParticleSnapshot c = takeSnapshot(b.state);
  const PivField grid = pivWindowGrid(100, 100, PivOptions{});
  const VelocityGrid front = particleField(b.model, a, c, b.mapping, grid, ParticleLayer::Front);
  const VelocityGrid depth = particleField(b.model, a, c, b.mapping, grid, ParticleLayer::Depth);
  const VelocityGrid flux = particleField(b.model, a, c, b.mapping, grid, ParticleLayer::Depth, true);
  for (size_t k = 0; k < front.size(); ++k) {
    ASSERT_TRUE(front.valid[k]);
    EXPECT_NEAR(front.vx[k], 0.025, 1e-12);
    EXPECT_NEAR(front.vz[k], -0.05, 1e-12);
    EXPECT_GT(depth.weight[k], front.weight[k]);  // half the lattice is at the back
    EXPECT_GT(front.weight[k], 0);
    // 32 x 32 mm windows hold about 41 particles of 4.19 mm^3 in 32 x 32 x 10 mm^3
    const double eps = depth.weight[k] * 4.18879e-9 / (0.032 * 0.032 * 0.01);
    EXPECT_NEAR(flux.vz[k], -0.05 * eps, 1e-6);
  }
  FieldAverage mean;
  mean.add(front);
  mean.add(front);
  EXPECT_NEAR(mean.mean().vz[0], -0.05, 1e-12);
  EXPECT_EQ(mean.mean().weight[0], 2);
  EXPECT_NEAR(difference(front, front).vx[3], 0, 1e-15);
}

// Particles jiggling about the sites of a packed lattice (spacing 5.3 mm against 32 mm windows),
// with no mean motion: selected halfway between the snapshots the windows find no displacement
// beyond the sampling noise; selected at the first snapshot (computed here by hand), the sharp
// window edges pick particles by where they sit about their site and find a false mean flow.
TEST(ParticleFieldTest, ParticlesJigglingInTheirCagesShowNoMeanFlow) {
  Bed bed;
  std::vector<Vec3> sites;
  for (double x = 1.5e-3; x < 0.1; x += 5.3e-3)
    for (double z = 1.5e-3; z < 0.1; z += 5.3e-3) sites.push_back({x, 0.001, z});
  State s;
  s.nParticles = int(sites.size());
  for (size_t i = 0; i < sites.size(); ++i) {
    s.position.push_back(sites[i]);
    s.radius.push_back(0.001);
    s.invMass.push_back(1);
    s.id.push_back(int(i));
  }
  const PivField grid = pivWindowGrid(100, 100, PivOptions{});
  std::mt19937 rng(11);
  std::normal_distribution<double> jiggle(0.0, 0.5e-3);
  const int pairs = 10000;
  FieldAverage mean;
  std::vector<double> startSum(grid.size(), 0.0), startCount(grid.size(), 0.0);
  for (int q = 0; q < pairs; ++q) {
    ParticleSnapshot snap[2];
    for (int t = 0; t < 2; ++t) {
      for (size_t i = 0; i < sites.size(); ++i) s.position[i] = sites[i] + Vec3{jiggle(rng), 0, jiggle(rng)};
      s.time = t;
      snap[t] = takeSnapshot(s);
    }
    mean.add(particleField(bed.model, snap[0], snap[1], bed.mapping, grid, ParticleLayer::Front));
    for (size_t i = 0; i < sites.size(); ++i) {  // by the position at the first snapshot
      const double cx = bed.mapping.pixelX(snap[0].position[i].x), cy = bed.mapping.pixelY(snap[0].position[i].z);
      for (int k = 0; k < int(grid.size()); ++k) {
        const double x0 = grid.originX + (k % grid.nx) * grid.step - 0.5, y0 = grid.originY + (k / grid.nx) * grid.step - 0.5;
        if (cx < x0 || cx >= x0 + grid.windowSize || cy < y0 || cy >= y0 + grid.windowSize) continue;
        startSum[k] += snap[1].position[i].x - snap[0].position[i].x;
        startCount[k] += 1;
      }
    }
  }
  const VelocityGrid m = mean.mean();
  double midpoint = 0, start = 0, particles = 0;
  for (size_t k = 0; k < m.size(); ++k) {
    midpoint += m.vx[k] * m.vx[k];
    start += std::pow(startSum[k] / startCount[k], 2);
    particles += startCount[k] / pairs;
  }
  midpoint = std::sqrt(midpoint / m.size());
  start = std::sqrt(start / m.size());
  const double noise = 0.5e-3 * std::sqrt(2.0 / (particles / m.size() * pairs));  // [m/s], Δt = 1 s
  std::printf("zero-mean jiggle over %d pairs, %.0f particles per window: RMS v_x %.3g m/s halfway, %.3g m/s "
              "at the first snapshot, sampling noise %.3g m/s\n", pairs, particles / m.size(), midpoint, start, noise);
  EXPECT_LT(midpoint, 1.3 * noise);
  EXPECT_GT(start, 3 * noise);  // the bias this test guards against is there without the halfway choice
}

// ParticleLayer::Visible weights each particle by the pixels where the front camera sees it first:
// a bead right behind a front bead of the same size is hidden; behind a smaller one its ring shows.
TEST(ParticleFieldTest, VisibleLayerCountsWhatTheCameraSees) {
  for (double backRadius : {0.001, 0.002}) {
    Bed b;
    for (int i = 0; i < b.state.nParticles; ++i)
      if (i % 2) b.state.position[i] = b.state.position[i - 1] + Vec3{0, 0.007, 0}, b.state.radius[i] = backRadius;
    const ParticleSnapshot a = takeSnapshot(b.state);
    for (int i = 0; i < b.state.nParticles; ++i) b.state.position[i] += Vec3{i % 2 ? -0.003 : 0.001, 0, 0};
    b.state.time = 0.1;
    const ParticleSnapshot c = takeSnapshot(b.state);
    const PivField grid = pivWindowGrid(100, 100, PivOptions{});
    const VelocityGrid v = particleField(b.model, a, c, b.mapping, grid, ParticleLayer::Visible);
    // hidden: the front beads' 0.01 m/s; a ring of 3/4 of the back bead's disc: (0.01 - 3 * 0.03) / 4
    const double expected = backRadius < 0.0015 ? 0.01 : (0.01 - 3 * 0.03) / 4;
    double worst = 0;
    for (size_t k = 0; k < v.size(); ++k) {
      ASSERT_TRUE(v.valid[k]);
      worst = std::max(worst, std::abs(v.vx[k] - expected));
      EXPECT_NEAR(v.vz[k], 0, 1e-12);
    }
    std::printf("visible layer, back bead radius %g mm: vx %.5f m/s expected %.5f, worst window off by %.5f\n",
                backRadius * 1e3, v.vx[0], expected, worst);
    EXPECT_LT(worst, backRadius < 0.0015 ? 1e-12 : 0.1 * std::abs(expected));
  }
}

TEST(ParticleFieldTest, PivVelocityTurnsImageYIntoUpwardZ) {
  PivField f = pivWindowGrid(64, 64, PivOptions{});
  for (size_t k = 0; k < f.size(); ++k) f.dx[k] = 1, f.dy[k] = -2, f.valid[k] = 1;
  const PixelMapping m{1000, 0, 0.064, 64, 64};
  const VelocityGrid v = pivVelocity(f, m, 0.1);
  EXPECT_NEAR(v.vx[0], 0.01, 1e-12);
  EXPECT_NEAR(v.vz[0], 0.02, 1e-12);
  EXPECT_NEAR(v.z[0], m.worldZ(v.py[0]), 1e-12);
}

// The split halves of 200 noisy samples of a fixed field find the noise of their mean, sigma
// sqrt(2 / 200) per vector for sigma per component; masked-out windows, however noisy, do not count.
TEST(ParticleFieldTest, SplitHalfNoiseIsTheNoiseOfTheMean) {
  PivField grid = pivWindowGrid(640, 640, PivOptions{});  // 77 x 77 windows
  const PixelMapping m{1000, 0, 0.64, 640, 640};
  std::mt19937 rng(7);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double sigma = 0.01;  // [m/s]
  FieldAverage halves[2], all;
  std::vector<uint8_t> mask(grid.size());
  for (size_t k = 0; k < grid.size(); ++k) mask[k] = k % 7 != 0;
  for (int s = 0; s < 200; ++s) {
    VelocityGrid v = pivVelocity(grid, m, 1.0);
    for (size_t k = 0; k < v.size(); ++k) {
      const double scale = mask[k] ? sigma : 100 * sigma;
      v.vx[k] = std::sin(0.1 * double(k)) + scale * gauss(rng);
      v.vz[k] = 0.5 + scale * gauss(rng);
      v.valid[k] = 1;
    }
    halves[s < 100 ? 0 : 1].add(v);
    all.add(v);
  }
  const double expected = sigma * std::sqrt(2.0 / 200);
  const double measured = splitHalfNoise(halves[0].mean(), halves[1].mean(), mask);
  std::printf("split-half noise %.5g m/s, expected %.5g m/s over %zu windows\n", measured, expected, grid.size());
  EXPECT_NEAR(measured, expected, 0.05 * expected);
  // the whole mean really scatters by that much about the fixed field
  const VelocityGrid mean = all.mean();
  double sum = 0;
  int count = 0;
  for (size_t k = 0; k < mean.size(); ++k)
    if (mask[k]) {
      sum += std::pow(mean.vx[k] - std::sin(0.1 * double(k)), 2) + std::pow(mean.vz[k] - 0.5, 2);
      ++count;
    }
  EXPECT_NEAR(std::sqrt(sum / count), expected, 0.05 * expected);
  EXPECT_EQ(splitHalfNoise(halves[0].mean(), halves[1].mean(), std::vector<uint8_t>(grid.size(), 0)), -1.0);
}

// A fixed field seen through Gaussian noise, sigma per component per sample, the noise held for
// `hold` consecutive samples (correlated in time) and independent between runs: `samples` samples
// in blocks of 8, as FieldAnalysis keeps them.
std::vector<FieldAverage> noisyBlocks(const PivField& grid, const PixelMapping& m, const std::vector<double>& ux,
                                      const std::vector<double>& uz, double sigma, int samples, int hold,
                                      std::mt19937& rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<FieldAverage> blocks((samples + 7) / 8);
  VelocityGrid v = pivVelocity(grid, m, 1.0);
  for (int s = 0; s < samples; ++s) {
    if (s % hold == 0)
      for (size_t k = 0; k < v.size(); ++k) {
        v.vx[k] = ux[k] + sigma * gauss(rng);
        v.vz[k] = uz[k] + sigma * gauss(rng);
        v.valid[k] = 1;
      }
    blocks[s / 8].add(v);
  }
  return blocks;
}

// The fixed field of the error tests, on the window grid of a 128 px image at 1 px per mm, seen
// through noise of sigma per component in `samples` samples held for `hold` in a row: with
// s^2 = sigma^2 / (samples / hold) per component of the mean, var(RMS^2) = 4 s^2 sum_w (|u_w|^2 +
// s^2) / W^2 and SE(RMS) = sqrt(var(RMS^2)) / (2 RMS).
struct KnownField {
  static constexpr double sigma = 0.1;
  static constexpr int samples = 200;
  PivField grid = pivWindowGrid(128, 128, PivOptions{});
  PixelMapping mapping{1000, 0, 0.128, 128, 128};
  std::vector<double> ux, uz;
  double trueSquare = 0, trueRms = 0;  // sum over the windows of |u|^2; the RMS of eq. 5.2
  std::vector<uint8_t> all;            // every window
  KnownField() : ux(grid.size()), uz(grid.size()), all(grid.size(), 1) {
    for (size_t k = 0; k < grid.size(); ++k) {
      ux[k] = 0.1 * std::sin(0.3 * double(k));
      uz[k] = 0.05 * std::cos(0.7 * double(k));
      trueSquare += ux[k] * ux[k] + uz[k] * uz[k];
    }
    trueRms = std::sqrt(trueSquare / double(grid.size()));
  }
  double meanNoise2(int hold) const { return sigma * sigma / (double(samples) / hold); }  // s^2
  double analyticRmsError(int hold) const {
    const double W = double(grid.size()), s2 = meanNoise2(hold);
    return std::sqrt(4 * s2 * (trueSquare + W * 2 * s2)) / W / (2 * trueRms);
  }
  std::vector<FieldAverage> noisy(int hold, std::mt19937& rng, int n = samples) const {
    return noisyBlocks(grid, mapping, ux, uz, sigma, n, hold, rng);
  }
};

// Over 300 realizations of 200 noisy samples of the known field, the jackknife error of the RMS is
// the scatter of the RMS between realizations and the analytic one. The RMS is biased up by about s^2 / RMS; the debiased one
// is not. Independent samples and samples correlated over 4 in a row.
TEST(ParticleFieldTest, JackknifeErrorOfTheRmsIsItsScatterAndRemovesTheNoiseBias) {
  const KnownField known;
  const double trueRms = known.trueRms;
  const std::vector<uint8_t>& mask = known.all;
  for (int hold : {1, 4}) {
    const double analytic = known.analyticRmsError(hold);
    const double bias = std::sqrt(trueRms * trueRms + 2 * known.meanNoise2(hold)) - trueRms;
    std::mt19937 rng(11 + hold);
    const int realizations = 300;
    double sumRms = 0, sumRms2 = 0, sumError = 0, sumDebiased = 0;
    for (int r = 0; r < realizations; ++r) {
      const JackknifeRms j = jackknifeRms(known.noisy(hold, rng), mask, 8);
      ASSERT_EQ(j.groups, 8);
      ASSERT_EQ(j.windows, int(mask.size()));
      sumRms += j.rms;
      sumRms2 += j.rms * j.rms;
      sumError += j.error;
      sumDebiased += j.debiased;
    }
    const double meanRms = sumRms / realizations, meanError = sumError / realizations;
    const double scatter = std::sqrt(sumRms2 / realizations - meanRms * meanRms);
    const double meanDebiased = sumDebiased / realizations, ofTheMean = scatter / std::sqrt(realizations);
    std::printf("hold %d: %zu windows, true RMS %.5f m/s; mean RMS %.5f (bias %.2e, expected %.2e), debiased %.5f "
                "(off by %.1e, the mean's error %.1e); jackknife error %.3e, scatter %.3e, analytic %.3e\n",
                hold, mask.size(), trueRms, meanRms, meanRms - trueRms, bias, meanDebiased, meanDebiased - trueRms,
                ofTheMean, meanError, scatter, analytic);
    EXPECT_NEAR(scatter, analytic, 0.1 * analytic);
    EXPECT_NEAR(meanError, analytic, 0.1 * analytic);
    EXPECT_NEAR(meanRms - trueRms, bias, 0.2 * bias);
    EXPECT_LT(std::abs(meanDebiased - trueRms), std::max(0.1 * bias, 3 * ofTheMean));
  }
  // too few blocks, or no window
  std::mt19937 rng(3);
  EXPECT_EQ(jackknifeRms(known.noisy(1, rng, 8), mask, 8).groups, 0);
  EXPECT_EQ(jackknifeRms(known.noisy(1, rng, 64), std::vector<uint8_t>(mask.size(), 0), 8).error, -1.0);
}

// The delete-half jackknife over the same kind of 300 realizations: its error of the 10-90 % range
// of v_z (a percentile statistic, table 3.1) is the scatter of that range between realizations, and
// its error of the RMS is the analytic one above, for independent samples and samples correlated
// over 4 in a row.
TEST(ParticleFieldTest, DeleteHalfJackknifeErrorOfTheVzRangeIsItsScatter) {
  const KnownField known;
  const std::vector<uint8_t>& mask = known.all;
  for (int hold : {1, 4}) {
    const double analytic = known.analyticRmsError(hold);
    std::mt19937 rng(21 + hold);
    const int realizations = 300;
    double sumRange = 0, sumRange2 = 0, sumRangeError = 0, sumRmsError = 0;
    for (int r = 0; r < realizations; ++r) {
      const std::vector<FieldAverage> blocks = known.noisy(hold, rng);
      const SubsampleError range = deleteHalfJackknife(blocks, mask, 8, vzRange);
      const SubsampleError rms = deleteHalfJackknife(blocks, mask, 8, fieldRms);
      ASSERT_EQ(range.groups, 8);
      ASSERT_EQ(range.subsamples, 70);  // C(8, 4)
      ASSERT_EQ(range.windows, int(mask.size()));
      sumRange += range.value;
      sumRange2 += range.value * range.value;
      sumRangeError += range.error;
      sumRmsError += rms.error;
    }
    const double meanRange = sumRange / realizations;
    const double scatter = std::sqrt(sumRange2 / realizations - meanRange * meanRange);
    const double rangeError = sumRangeError / realizations, rmsError = sumRmsError / realizations;
    std::printf("hold %d: v_z range %.5f m/s, delete-half jackknife error %.3e, scatter %.3e (ratio %.3f); RMS error "
                "%.3e, analytic %.3e (ratio %.3f)\n",
                hold, meanRange, rangeError, scatter, rangeError / scatter, rmsError, analytic, rmsError / analytic);
    EXPECT_NEAR(rangeError, scatter, 0.15 * scatter);
    EXPECT_NEAR(rmsError, analytic, 0.1 * analytic);
  }
  std::mt19937 rng(3);
  EXPECT_EQ(deleteHalfJackknife(known.noisy(1, rng, 8), mask, 8, vzRange).groups, 0);
  EXPECT_EQ(deleteHalfJackknife(known.noisy(1, rng, 64), std::vector<uint8_t>(mask.size(), 0), 8, vzRange).error, -1.0);
  // seven blocks: six groups of them, all of the samples
  const SubsampleError six = deleteHalfJackknife(known.noisy(1, rng, 56), mask, 8, vzRange);
  EXPECT_EQ(six.groups, 6);
  EXPECT_EQ(six.subsamples, 20);  // C(6, 3)
}

}  // namespace
}  // namespace vibrobed::sim
