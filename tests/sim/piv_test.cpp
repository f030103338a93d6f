// Tests sim/analysis/piv.cpp on synthetic image pairs (sim/analysis/synthetic_piv.h) (VALIDATION.md §5, V1 and V2):
// Gaussian particle images of 2-3 px and 8 px, a dense two-tone bead mode, known displacements.
#include "sim/analysis/piv.h"
#include "sim/analysis/synthetic_piv.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <vector>

#include "support/cpu_time.h"

namespace vibrobed::sim {
namespace {

// short local names for the shared generator and error statistics (sim/analysis/synthetic_piv.h)
using Pair = SyntheticPair;
using ErrorStats = PivErrorStats;
Pair makePair(Seeding seeding, int w, int h, const Displacement& u, unsigned seed) {
  return makeSyntheticPair(seeding, w, h, u, seed);
}
void accumulate(const PivField& f, const Displacement& u, ErrorStats& s, double& sq) { accumulatePivErrors(f, u, s, sq); }
void finish(ErrorStats& s, double sq) { finishPivErrors(s, sq); }
Displacement uniform(double dx, double dy) { return uniformDisplacement(dx, dy); }

// V1: uniform shifts drawn in [0, 8]^2, one per image pair
ErrorStats uniformShiftErrors(Seeding seeding, const PivOptions& o, int pairs, int size) {
  std::mt19937 rng(1234 + int(seeding) * 17 + o.windowSize);
  std::uniform_real_distribution<double> shift(0, 8);
  ErrorStats s;
  double sq = 0;
  for (int p = 0; p < pairs; ++p) {
    const Displacement u = uniform(shift(rng), shift(rng));
    const Pair pair = makePair(seeding, size, size, u, 100 + p);
    accumulate(computePiv(pair.a, pair.b, o), u, s, sq);
  }
  finish(s, sq);
  return s;
}

PivOptions options(int window, int step, int passes, WindowShift shift = WindowShift::Integer) {
  PivOptions o;
  o.windowShift = shift;
  o.windowSize = window;
  o.overlap = 1.0 - double(step) / window;
  o.passes = passes;
  return o;
}

const char* shiftName(WindowShift s) {
  return s == WindowShift::Integer ? "integer" : s == WindowShift::SubPixel ? "subpixel" : "deform";
}

struct V1Case {
  Seeding seeding;
  int window;
  double target;       // VALIDATION.md V1
  WindowShift method;  // the window placement the target is checked with
  int pairs;           // image pairs averaged over
};

// Small (2-3 px) particle images are interpolated poorly, so window deformation adds error there
// and the integer shift is checked; 8 px particles and beads are checked with deformation (the
// integer shift gives 0.12 px for 8 px particles at N = 32, above the 0.10 px target). The RMS is a
// statistic over few independent windows: at N = 32 eight 256 x 256 pairs give about 500, so its
// own scatter is about 3 %; the 2-3 px case, whose target is closest, averages 24 pairs (the first
// eight alone give 0.0258 px, 48 pairs 0.0235 px).
const V1Case kV1Cases[] = {{Seeding::Small, 32, 0.025, WindowShift::Integer, 24},
                           {Seeding::Large, 32, 0.10, WindowShift::Deform, 8},
                           {Seeding::Beads, 32, 0.035, WindowShift::Deform, 8},
                           {Seeding::Small, 64, 0.012, WindowShift::Integer, 16},
                           {Seeding::Large, 64, 0.055, WindowShift::Deform, 8},
                           {Seeding::Beads, 64, 0.022, WindowShift::Deform, 8}};

TEST(Piv, V1UniformSubpixelShifts) {
  for (const V1Case& c : kV1Cases) {
    for (WindowShift method : {WindowShift::Integer, WindowShift::Deform}) {
      const PivOptions o = options(c.window, c.window / 2, 2, method);
      const ErrorStats s = uniformShiftErrors(c.seeding, o, c.pairs, c.window == 32 ? 256 : 384);
      std::printf("[V1] %-6s N=%3d %-8s: rms %.4f px (target %.3f), bias (%+.4f, %+.4f), "
                  "outliers %d/%d, %d pairs\n",
                  seedingName(c.seeding), c.window, shiftName(method), s.rms, c.target, s.biasX,
                  s.biasY, s.outliers, s.vectors, c.pairs);
      if (method != c.method) continue;
      EXPECT_LE(s.rms, c.target) << seedingName(c.seeding) << " N=" << c.window;
      EXPECT_LE(s.outlierFraction(), 0.01) << seedingName(c.seeding) << " N=" << c.window;
    }
  }
}

// The self-centred centroid (PeakFit::Centroid, half-width 2.5 px) meets every V1 target with the
// plain two-pass integer window shift, including the 8 px and bead cases for which the Gaussian
// fit needs window deformation; its mean error over the sub-pixel part of the shift stays below
// 0.02 px (peak locking) for small particles and beads.
TEST(Piv, V1CentroidPeakMeetsTheTargetsWithoutDeformation) {
  for (const V1Case& c : kV1Cases) {  // every case with the integer shift, whatever c.method says
    PivOptions o = options(c.window, c.window / 2, 2);
    o.peakFit = PeakFit::Centroid;
    const ErrorStats s = uniformShiftErrors(c.seeding, o, c.pairs, c.window == 32 ? 256 : 384);
    std::printf("[V1 centroid] %-6s N=%3d integer : rms %.4f px (target %.3f), bias (%+.4f, %+.4f), "
                "outliers %d/%d, %d pairs\n",
                seedingName(c.seeding), c.window, s.rms, c.target, s.biasX, s.biasY, s.outliers, s.vectors, c.pairs);
    EXPECT_LE(s.rms, c.target) << seedingName(c.seeding) << " N=" << c.window;
    EXPECT_LE(s.outlierFraction(), 0.01) << seedingName(c.seeding) << " N=" << c.window;
  }
  for (Seeding seeding : {Seeding::Small, Seeding::Beads}) {
    PivOptions o = options(32, 16, 2);
    o.peakFit = PeakFit::Centroid;
    double worst = 0;
    for (int t = 0; t < 10; ++t) {
      const Displacement u = uniform(2 + t / 10.0, 3 + t / 10.0);
      ErrorStats s;
      double sq = 0;
      for (int p = 0; p < 2; ++p) {
        const Pair pair = makePair(seeding, 256, 256, u, 500 + 7 * t + p);
        accumulate(computePiv(pair.a, pair.b, o), u, s, sq);
      }
      finish(s, sq);
      worst = std::max(worst, std::abs(0.5 * (s.biasX + s.biasY)));
    }
    std::printf("[peak locking, centroid] %s: max |mean error| over the sub-pixel part %.4f px\n", seedingName(seeding), worst);
    EXPECT_LE(worst, 0.02) << seedingName(seeding);
  }
}

// the same 2-3 px, N = 32 case over 96 pairs (about 6000 independent windows)
TEST(PivLong, V1SmallParticlesAt32MeetTheTarget) {
  const ErrorStats s = uniformShiftErrors(Seeding::Small, options(32, 16, 2, WindowShift::Integer), 96, 256);
  std::printf("[V1] small  N= 32 integer : rms %.4f px over 96 pairs (VALIDATION.md target 0.025)\n", s.rms);
  EXPECT_LE(s.rms, 0.025);
}

// the in-plane-loss correction matters: without it a single pass is pulled towards zero
TEST(Piv, V1OverlapCorrectionRemovesBias) {
  PivOptions o = options(32, 16, 1);
  o.medianThreshold = 0;
  const Displacement u = uniform(6.3, 5.7);
  ErrorStats with, without;
  double sqWith = 0, sqWithout = 0;
  for (int p = 0; p < 4; ++p) {
    const Pair pair = makePair(Seeding::Large, 256, 256, u, 300 + p);
    accumulate(computePiv(pair.a, pair.b, o), u, with, sqWith);
    o.overlapCorrection = false;
    accumulate(computePiv(pair.a, pair.b, o), u, without, sqWithout);
    o.overlapCorrection = true;
  }
  finish(with, sqWith);
  finish(without, sqWithout);
  std::printf("[V1] 8 px, N=32, single pass, shift (6.3, 5.7): bias (%+.3f, %+.3f) rms %.3f with "
              "overlap correction, (%+.3f, %+.3f) rms %.3f without\n",
              with.biasX, with.biasY, with.rms, without.biasX, without.biasY, without.rms);
  EXPECT_LT(without.biasX, -0.1);
  EXPECT_LT(without.biasY, -0.1);
  EXPECT_LT(std::abs(with.biasX), 0.5 * std::abs(without.biasX));
  EXPECT_LT(std::abs(with.biasY), 0.5 * std::abs(without.biasY));
}

TEST(Piv, PeakLockingBelowTwoHundredthsOfAPixel) {
  for (PeakFit fit : {PeakFit::Gaussian, PeakFit::Gaussian2D}) {
    PivOptions o = options(32, 16, 2);
    o.peakFit = fit;
    const char* name = fit == PeakFit::Gaussian ? "3-point fits" : "2-D fit";
    double worst = 0, sinAmp = 0;
    const int steps = 10;
    for (int t = 0; t < steps; ++t) {
      const double frac = double(t) / steps;
      const Displacement u = uniform(2 + frac, 3 + frac);
      ErrorStats s;
      double sq = 0;
      for (int p = 0; p < 2; ++p) {
        const Pair pair = makePair(Seeding::Small, 256, 256, u, 500 + 7 * t + p);
        accumulate(computePiv(pair.a, pair.b, o), u, s, sq);
      }
      finish(s, sq);
      const double bias = 0.5 * (s.biasX + s.biasY);
      worst = std::max(worst, std::abs(bias));
      sinAmp += 2.0 / steps * bias * std::sin(2 * M_PI * frac);
      std::printf("[peak locking, %s] fractional shift %.2f: mean error %+.4f px\n", name, frac, bias);
    }
    std::printf("[peak locking, %s] max |mean error| %.4f px, sin(2 pi f) amplitude %+.4f px\n", name, worst, sinAmp);
    EXPECT_LE(worst, 0.02) << name;
  }
}

// Elliptical particle images (sigma 2 px by 1 px, major axis at 45 degrees, 256 x 256, about 16
// particles per 32 px window) moved by (0, dy): the correlation peak is a Gaussian with tilted
// axes, ln R = -(a x^2 + 2 b x y + c y^2) about the shift with b / a = -0.6, so the 3-point fit
// along the row through the integer peak reads x = b / a * dy instead of 0. The 2-D fit
// (PeakFit::Gaussian2D) has the cross term and reads both components.
TEST(Piv, TiltedParticleImagesNeedTheTwoDimensionalFit) {
  const double c45 = std::sqrt(0.5);
  auto render = [&](const std::vector<double>& px, const std::vector<double>& py, double dy) {
    std::vector<double> sum(256 * 256, 0.0);
    for (size_t p = 0; p < px.size(); ++p) {
      const double cx = px[p], cy = py[p] + dy;
      for (int y = std::max(0, int(cy) - 7); y <= std::min(255, int(cy) + 7); ++y)
        for (int x = std::max(0, int(cx) - 7); x <= std::min(255, int(cx) + 7); ++x) {
          const double u = c45 * (x - cx + y - cy), v = c45 * (y - cy - x + cx);  // along, across the axis
          sum[y * 256 + x] += 180 * std::exp(-0.5 * (u * u / 4 + v * v / 1));
        }
    }
    GreyImage g(256, 256);
    for (size_t k = 0; k < sum.size(); ++k) g.pixels[k] = uint8_t(std::min(255.0, std::lround(sum[k]) * 1.0));
    return g;
  };
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> at(-4, 260);
  double meanX[2] = {0, 0}, meanY[2] = {0, 0}, rmsX[2] = {0, 0};
  int n = 0;
  const double dy = 0.3;
  for (int pair = 0; pair < 4; ++pair) {
    std::vector<double> px(1100), py(1100);
    for (size_t p = 0; p < px.size(); ++p) px[p] = at(rng), py[p] = at(rng);
    const GreyImage a = render(px, py, -dy / 2), b = render(px, py, dy / 2);
    for (int fit = 0; fit < 2; ++fit) {
      PivOptions o = options(32, 16, 2);
      o.peakFit = fit ? PeakFit::Gaussian2D : PeakFit::Gaussian;
      const PivField f = computePiv(a, b, o);
      for (size_t k = 0; k < f.size(); ++k) {
        meanX[fit] += f.dx[k], meanY[fit] += f.dy[k] - dy, rmsX[fit] += f.dx[k] * f.dx[k];
        if (fit == 0) ++n;
      }
    }
  }
  for (int fit = 0; fit < 2; ++fit) {
    meanX[fit] /= n, meanY[fit] /= n, rmsX[fit] = std::sqrt(rmsX[fit] / n);
    std::printf("[tilted particles] shift (0, %.2f) px, %s: x reads %+.4f px (RMS %.4f), y error %+.4f px, %d windows\n",
                dy, fit ? "2-D fit" : "3-point fits", meanX[fit], rmsX[fit], meanY[fit], n);
  }
  EXPECT_LT(std::abs(meanX[1]), 0.01);  // b / a * dy = -0.18 px for the separable fits
  EXPECT_LT(rmsX[1], 0.05);             // the random error of ~16 particles per window (0.032 measured)
  EXPECT_LT(std::abs(meanY[1]), 0.01);
}

// V1 with the 2-D fit: on round particle images it meets every target the 3-point fit meets, with
// the same window placement.
TEST(Piv, V1TwoDimensionalFitMeetsTheTargets) {
  for (const V1Case& c : kV1Cases) {
    PivOptions o = options(c.window, c.window / 2, 2, c.method);
    o.peakFit = PeakFit::Gaussian2D;
    const ErrorStats s = uniformShiftErrors(c.seeding, o, c.pairs, c.window == 32 ? 256 : 384);
    std::printf("[V1 2-D fit] %-6s N=%3d %-8s: rms %.4f px (target %.3f), bias (%+.4f, %+.4f), outliers %d/%d, %d pairs\n",
                seedingName(c.seeding), c.window, shiftName(c.method), s.rms, c.target, s.biasX, s.biasY, s.outliers,
                s.vectors, c.pairs);
    EXPECT_LE(s.rms, c.target) << seedingName(c.seeding) << " N=" << c.window;
    EXPECT_LE(s.outlierFraction(), 0.01) << seedingName(c.seeding) << " N=" << c.window;
  }
}

// A window whose particles move by two amounts (30 % stay, 70 % move 1 px, mixed at random, as
// beads next to a rough wall): eqs. 3.4-3.5 average the particles, 0.7 px. On the cone-shaped
// peaks of hard-edged beads the 3-point Gaussian fit finds the maximum, which sits near the median
// (1 px); the self-centred centroid (PeakFit::Centroid) reads the mean.
TEST(Piv, CentroidPeakReadsTheMeanOfMixedDisplacements) {
  auto slowShare = [](double x, double y) {
    const double h = std::sin(12.9898 * x + 78.233 * y) * 43758.5453;
    return h - std::floor(h);
  };
  const Displacement u = [&](double x, double y, double* du, double* dv) {
    *du = slowShare(x, y) < 0.3 ? 0.0 : 1.0;
    *dv = 0;
  };
  double mean[2] = {0, 0};
  int count = 0;
  for (int fit = 0; fit < 2; ++fit) {
    PivOptions o = options(32, 16, 2);
    o.peakFit = fit ? PeakFit::Centroid : PeakFit::Gaussian;
    count = 0;
    for (int p = 0; p < 4; ++p) {
      const Pair pair = makePair(Seeding::Beads, 256, 256, u, 900 + p);
      const PivField f = computePiv(pair.a, pair.b, o);
      for (size_t k = 0; k < f.size(); ++k) mean[fit] += f.dx[k], ++count;
    }
    mean[fit] /= count;
  }
  std::printf("[mixed displacements] beads, 30 %% at 0 px and 70 %% at 1 px (mean 0.70): Gaussian fit %.3f px, "
              "centroid %.3f px over %d windows\n", mean[0], mean[1], count);
  // measured: 0.870 and 0.829 px (half-width 2.5 px; 4.5 px gives 0.763): closer, not equal, to the
  // mean, since the square sees only the top of the peak
  EXPECT_GT(mean[0], 0.80);
  EXPECT_LT(std::abs(mean[1] - 0.70), std::abs(mean[0] - 0.70) - 0.03);
}

// V2: shear and a Lamb-Oseen vortex, two passes with window shifting
TEST(Piv, V2ShearAndVortex) {
  const int size = 256;
  const Displacement shear = [](double, double y, double* u, double* v) {
    *u = 0.03 * (y - 128.0);
    *v = 0;
  };
  const Displacement vortex = [](double x, double y, double* u, double* v) {
    const double rx = x - 128, ry = y - 128, r2 = rx * rx + ry * ry, rc = 70, circ = 2 * M_PI * 300;
    const double vt_r = r2 > 1e-9 ? circ / (2 * M_PI * r2) * (1 - std::exp(-r2 / (rc * rc)))
                                  : circ / (2 * M_PI * rc * rc);
    *u = -vt_r * ry;
    *v = vt_r * rx;
  };
  struct Case {
    const char* name;
    Displacement u;
    Seeding seeding;
    double limit;
  };
  const Case cases[] = {{"shear", shear, Seeding::Small, 0.07},
                        {"shear", shear, Seeding::Large, 0.13},
                        {"vortex", vortex, Seeding::Small, 0.07},
                        {"vortex", vortex, Seeding::Large, 0.13}};
  for (const Case& c : cases)
    for (WindowShift method : {WindowShift::Integer, WindowShift::Deform}) {
      const PivOptions o = options(32, 8, 2, method);
      ErrorStats s;
      double sq = 0;
      int flagged = 0;
      for (int p = 0; p < 3; ++p) {
        const Pair pair = makePair(c.seeding, size, size, c.u, 700 + p);
        const PivField f = computePiv(pair.a, pair.b, o);
        accumulate(f, c.u, s, sq);
        for (uint8_t v : f.valid) flagged += !v;
      }
      finish(s, sq);
      std::printf("[V2] %-6s %-6s N=32 %-8s: rms %.4f px (target %.2f), outliers %d/%d, "
                  "median-flagged %d\n",
                  c.name, seedingName(c.seeding), shiftName(method), s.rms, c.limit, s.outliers,
                  s.vectors, flagged);
      if (method != WindowShift::Deform) continue;  // the targets need window deformation
      EXPECT_LE(s.rms, c.limit) << c.name << " " << seedingName(c.seeding);
      EXPECT_LE(s.outlierFraction(), 0.01) << c.name << " " << seedingName(c.seeding);
    }
}

TEST(Piv, MedianTestFlagsPlantedOutliersButNotSmoothShearBorders) {
  const Displacement shear = [](double, double y, double* u, double* v) {
    *u = 0.04 * (y - 128.0);
    *v = 0.01 * (y - 128.0);
  };
  const Pair pair = makePair(Seeding::Small, 256, 256, shear, 900);
  const PivField clean = computePiv(pair.a, pair.b, options(32, 8, 2));
  int flaggedClean = 0, flaggedBorder = 0;
  for (int j = 0; j < clean.ny; ++j)
    for (int i = 0; i < clean.nx; ++i) {
      const bool bad = !clean.valid[clean.index(i, j)];
      flaggedClean += bad;
      flaggedBorder += bad && (i == 0 || j == 0 || i == clean.nx - 1 || j == clean.ny - 1);
    }
  std::printf("[median] smooth shear: %d of %zu flagged, %d on the border\n", flaggedClean,
              clean.size(), flaggedBorder);
  EXPECT_EQ(flaggedBorder, 0);
  EXPECT_EQ(flaggedClean, 0);

  // planted outliers, including corners and edges
  PivField planted = clean;
  const int spots[][2] = {{0, 0}, {5, 0}, {planted.nx - 1, 7}, {10, 10}, {14, 3}, {20, planted.ny - 1}};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jump(-6, 6);
  for (auto& s : spots) {
    const int k = planted.index(s[0], s[1]);
    planted.dx[k] += 3 + std::abs(jump(rng));
    planted.dy[k] += jump(rng);
  }
  const int flagged = applyMedianTest(planted, 2.0, 0.1);
  int caught = 0;
  for (auto& s : spots) caught += !planted.valid[planted.index(s[0], s[1])];
  std::printf("[median] planted %zu outliers: %d caught, %d flagged in total\n", std::size(spots),
              caught, flagged);
  EXPECT_EQ(caught, int(std::size(spots)));
  EXPECT_LE(flagged, int(std::size(spots)) + 2);

  // replacement brings them back near the truth
  replaceInvalid(planted);
  for (auto& s : spots) {
    const int k = planted.index(s[0], s[1]);
    double tu, tv;
    shear(planted.x[k], planted.y[k], &tu, &tv);
    EXPECT_NEAR(planted.dx[k], tu, 0.3);
    EXPECT_NEAR(planted.dy[k], tv, 0.3);
  }
}

TEST(Piv, TimeAverageSkipsInvalidVectors) {
  PivField a, b;
  for (PivField* f : {&a, &b}) {
    f->resize(2, 1);
    f->windowSize = 32;
    f->step = 16;
  }
  a.dx = {1.0, 2.0};
  b.dx = {3.0, 100.0};
  a.valid = {1, 1};
  b.valid = {1, 0};
  const PivField m = averageFields({a, b});
  EXPECT_DOUBLE_EQ(m.dx[0], 2.0);
  EXPECT_DOUBLE_EQ(m.dx[1], 2.0);
  EXPECT_EQ(m.snr[1], 1.0);
}

TEST(Piv, GridPositionsAndBadInput) {
  const Pair pair = makePair(Seeding::Small, 96, 64, uniform(1, 0), 42);
  const PivField f = computePiv(pair.a, pair.b, options(32, 16, 1));
  ASSERT_EQ(f.nx, 5);
  ASSERT_EQ(f.ny, 3);
  EXPECT_DOUBLE_EQ(f.x[0], 15.5);  // columns 0 .. 31
  EXPECT_DOUBLE_EQ(f.y[f.index(0, 1)], 31.5);
  PivOptions o;
  o.windowSize = 128;
  EXPECT_THROW(computePiv(pair.a, pair.b, o), std::invalid_argument);
  o.windowSize = 24;
  EXPECT_THROW(computePiv(pair.a, pair.b, o), std::invalid_argument);
  GreyImage other(64, 64);
  EXPECT_THROW(computePiv(pair.a, other, PivOptions{}), std::invalid_argument);
  o = options(32, 16, 1);
  o.peakFit = PeakFit::Centroid;
  o.centroidRadius = 9;  // above N / 4
  EXPECT_THROW(computePiv(pair.a, pair.b, o), std::invalid_argument);
}

TEST(Piv, DeterministicAcrossThreadCounts) {
  const Pair pair = makePair(Seeding::Small, 256, 192, uniform(2.3, -1.7), 77);
  omp_set_num_threads(1);
  const PivField one = computePiv(pair.a, pair.b, PivOptions{});
  omp_set_num_threads(2);
  const PivField two = computePiv(pair.a, pair.b, PivOptions{});
  EXPECT_EQ(one.dx, two.dx);
  EXPECT_EQ(one.dy, two.dy);
  EXPECT_EQ(one.valid, two.valid);
}

// best of reps runs of computePiv: the shortest wall time and the shortest CPU time on `clock`
// (this thread's, or the whole process's); returns the number of windows
size_t bestPivTimes(const Pair& pair, const PivOptions& o, int reps, clockid_t clock, double* wall, double* cpu) {
  *wall = *cpu = 1e30;
  size_t windows = 0;
  for (int rep = 0; rep < reps; ++rep) {
    const double c0 = test::cpuSeconds(clock);
    const auto t0 = std::chrono::steady_clock::now();
    const PivField f = computePiv(pair.a, pair.b, o);
    *wall = std::min(*wall, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    *cpu = std::min(*cpu, test::cpuSeconds(clock) - c0);
    windows = f.size();
  }
  return windows;
}

// best of 15: windows per second of wall time, and (1 thread) per second of this thread's CPU
// time, which other processes on a shared machine do not disturb
void windowsPerSecond(const Pair& pair, int window, int threads, double* wall, double* cpu,
                      PeakFit fit = PeakFit::Gaussian) {
  PivOptions o = options(window, window / 4, 1);
  o.peakFit = fit;
  o.medianThreshold = 0;
  omp_set_num_threads(threads);
  computePiv(pair.a, pair.b, o);  // warm-up, not timed
  // best of 15: single runs on this machine vary by up to 1.7x, and slow spells of other tenants
  // last seconds (a fresh-clone run read 19,900 best of 7; the next two read 32,900 and 21,700)
  double bestWall, bestCpu;
  const size_t windows = bestPivTimes(pair, o, 15, CLOCK_THREAD_CPUTIME_ID, &bestWall, &bestCpu);
  *wall = windows / bestWall;
  *cpu = windows / bestCpu;
}

// the peak fits' rates on 1 thread, windows per second of this thread's CPU time, best of 15
// rounds that run each fit once in turn: a slow spell of other tenants (or of the other hyperthread
// of a shared core, which slows CPU time too) then stretches every fit's round alike, where fits
// timed one after the other read ratios off by 1.7x (a fresh-clone suite read 0.60 for the 2-D fit
// at 64 px, side by side 0.9-1.0)
std::vector<double> peakFitRates(const Pair& pair, int window, const std::vector<PeakFit>& fits) {
  omp_set_num_threads(1);
  std::vector<PivOptions> opts;
  for (PeakFit fit : fits) {
    PivOptions o = options(window, window / 4, 1);
    o.peakFit = fit;
    o.medianThreshold = 0;
    computePiv(pair.a, pair.b, o);  // warm-up, not timed
    opts.push_back(o);
  }
  std::vector<double> best(fits.size(), 1e30);
  size_t windows = 0;
  for (int rep = 0; rep < 15; ++rep)
    for (size_t i = 0; i < fits.size(); ++i) {
      double wall, cpu;
      windows = bestPivTimes(pair, opts[i], 1, CLOCK_THREAD_CPUTIME_ID, &wall, &cpu);
      best[i] = std::min(best[i], cpu);
    }
  std::vector<double> rates;
  for (double t : best) rates.push_back(windows / t);
  return rates;
}

TEST(Piv, SpeedWindowsPerSecond) {
  const Pair pair = makePair(Seeding::Small, 768, 768, uniform(3.2, 1.4), 11);
  const int threads = std::min(2, omp_get_num_procs());
  for (int window : {32, 64}) {
    double wall1, cpu1, wall2, cpu2;
    windowsPerSecond(pair, window, 1, &wall1, &cpu1);
    windowsPerSecond(pair, window, threads, &wall2, &cpu2);
    std::printf("[speed] %dx%d single pass: %.0f windows/s per CPU-second on 1 thread (%.0f wall), "
                "%.0f wall on %d threads\n",
                window, window, cpu1, wall1, wall2, threads);
    const std::vector<double> r =
        peakFitRates(pair, window, {PeakFit::Gaussian, PeakFit::Centroid, PeakFit::Gaussian2D});
    std::printf("[speed] %dx%d single pass, fits in turn: Gaussian %.0f, centroid %.0f (%.2f of the Gaussian "
                "fit's), 2-D fit %.0f (%.2f) windows/s per CPU-second on 1 thread\n",
                window, window, r[0], r[1], r[1] / r[0], r[2], r[2] / r[0]);
    // the 20,000: the best of the 30 Gaussian passes above (the machine's own rate drifts
    // over tens of seconds, 20,900-41,500 on quiet cores)
    if (window == 32) { EXPECT_GE(std::max(cpu1, r[0]), 20000.0); }
    // the option costs at most ~40 % more per window (measured 0.94-1.34 of the Gaussian rate side by side)
    EXPECT_GE(r[1], 0.7 * r[0]) << window;
    EXPECT_GE(r[2], 0.7 * r[0]) << window;  // nine logarithms per window against the FFTs
  }
  omp_set_num_threads(omp_get_num_procs());
}

// The reference case: a 1280 x 1024 pair, 32 px windows at 75 % overlap (~20,000 windows),
// two passes and the median test, on 2 threads: "about a second" (the best of 10, about 10 s: on the
// noisy cores of session 23 the best of 3 read 0.82-1.47 s alone, and the best of 5 1.53 s once in a
// slow spell of the whole suite's end, against 0.82-0.95 s just after; docs/benchmarks.md has 0.62 s
// from an earlier session).
TEST(Piv, CameraSizedPairTakesAboutASecondOnTwoThreads) {
  const Pair pair = makePair(Seeding::Small, 1280, 1024, uniform(3.2, 1.4), 12);
  PivOptions o = options(32, 8, 2);
  omp_set_num_threads(std::min(2, omp_get_num_procs()));
  double best, bestCpu;
  const size_t windows = bestPivTimes(pair, o, 10, CLOCK_PROCESS_CPUTIME_ID, &best, &bestCpu);
  omp_set_num_threads(omp_get_num_procs());
  // the CPU seconds of both threads, halved: the wall time on two cores of its own (other processes
  // on a shared machine stretch the wall time, not this)
  const double ownCores = bestCpu / 2;
  std::printf("[speed] 1280x1024, 32 px windows at 75 %% overlap, 2 passes + median test, %d threads: %zu windows in %.3f s "
              "wall, %.3f CPU-s (%.3f s on two cores of its own)\n", std::min(2, omp_get_num_procs()), windows, best, bestCpu,
              ownCores);
  EXPECT_GT(windows, 19000u);
  EXPECT_LT(ownCores, 1.5);  // "about a second"
}

}  // namespace
}  // namespace vibrobed::sim
