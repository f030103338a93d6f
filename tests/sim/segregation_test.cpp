// Tests sim/analysis/segregation.cpp: the classifier on synthetic profiles of all four classes
// and near its thresholds, and the profile of a hand-built State.
#include "sim/analysis/segregation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "support/fixture.h"

namespace vibrobed::sim {
namespace {

// 20 bins of equal solids volume 1; species 0 (bronze, densest) has fraction c(bin).
ConcentrationProfile profileOf(const std::function<double(int)>& c, int nBins = 20) {
  std::vector<std::vector<double>> v;
  for (int b = 0; b < nBins; ++b) v.push_back({c(b), 1 - c(b)});
  return makeProfile(v, 0);
}

// bronze fills bins [first, last], the rest is glass
ConcentrationProfile layer(int first, int last) {
  return profileOf([=](int b) { return b >= first && b <= last ? 1.0 : 0.0; });
}

TEST(Segregation, FourClassesOfCleanLayers) {
  EXPECT_EQ(classifySegregation(layer(15, 19)), "top");
  EXPECT_EQ(classifySegregation(layer(8, 12)), "middle");
  EXPECT_EQ(classifySegregation(layer(0, 4)), "bottom");
  EXPECT_EQ(classifySegregation(profileOf([](int) { return 0.25; })), "mixed");
  const SegregationMeasures top = measureSegregation(layer(15, 19));
  EXPECT_NEAR(top.meanFraction, 0.25, 1e-12);
  EXPECT_GT(top.intensity, 0.9);
  EXPECT_NEAR(top.otherAbove, 0.0, 1e-12);
  EXPECT_NEAR(top.otherBelow, 1.0, 1e-12);
}

TEST(Segregation, NoisyMixIsMixed) {
  // +-0.1 deterministic scatter around c0 = 0.25 (a mix with small clusters, fig. 4.7)
  const ConcentrationProfile p = profileOf([](int b) { return 0.25 + 0.1 * std::sin(2.7 * b * b + 1.0); });
  const SegregationMeasures m = measureSegregation(p);
  EXPECT_LT(m.intensity, 0.3);
  EXPECT_EQ(classifySegregation(p), "mixed");
}

TEST(Segregation, LooseSurfaceBinsDoNotCount) {
  // bronze on top of a bed in flight: the top bins hold little volume (height, not volume, bins)
  std::vector<std::vector<double>> v;
  for (int b = 0; b < 14; ++b) v.push_back({0.0, 1.0});
  for (int b = 14; b < 18; ++b) v.push_back({1.0, 0.0});
  v.push_back({0.02, 0.03});  // a few particles above the surface, mostly glass
  v.push_back({0.0, 0.01});
  EXPECT_EQ(classifySegregation(makeProfile(v, 0)), "top");
}

TEST(Segregation, GlassCapThreshold) {
  // bronze on top under a glass cap: 1 bin (5 % of the bed, 6.7 % of the glass) is still "top"
  // (surface tilting), 2 bins (13 %) too, 3 bins (20 % of the glass) make a sandwich.
  const ConcentrationProfile thin = layer(13, 17), thick = layer(12, 16);
  EXPECT_EQ(classifySegregation(layer(14, 18)), "top");
  EXPECT_LT(measureSegregation(thin).otherAbove, 0.15);
  EXPECT_EQ(classifySegregation(thin), "top");
  EXPECT_GE(measureSegregation(thick).otherAbove, 0.15);
  EXPECT_EQ(classifySegregation(thick), "middle");
  // the same at the bottom: a thin glass floor under bronze is "bottom"
  EXPECT_EQ(classifySegregation(layer(2, 6)), "bottom");
  EXPECT_EQ(classifySegregation(layer(3, 7)), "middle");
  // an impure bronze-on-top layer (20 % of the bronze left in the glass) is still "top"
  EXPECT_EQ(classifySegregation(profileOf([](int b) { return b >= 16 ? 1.0 : 1.0 / 16; })), "top");
}

TEST(Segregation, IntensityThreshold) {
  // linear gradient c = c0 + a (2 b / 19 - 1): I ~ 1.33 a; a = 0.15 -> mixed, a = 0.25 -> top
  auto gradient = [](double a) { return profileOf([a](int b) { return 0.25 + a * (2.0 * b / 19 - 1); }); };
  const SegregationMeasures weak = measureSegregation(gradient(0.15)), strong = measureSegregation(gradient(0.25));
  EXPECT_LT(weak.intensity, 0.3);
  EXPECT_GT(strong.intensity, 0.3);
  EXPECT_EQ(classifySegregation(gradient(0.15)), "mixed");
  EXPECT_EQ(classifySegregation(gradient(0.25)), "top");
  EXPECT_EQ(classifySegregation(gradient(-0.25)), "bottom");
  // thresholds are parameters
  ClassifierThresholds strict;
  strict.mixedIntensity = 0.5;
  EXPECT_EQ(classifySegregation(gradient(0.25), strict), "mixed");
}

TEST(Segregation, SmallBedsGetFewerSlices) {
  ConcentrationProfile p = layer(15, 19);
  p.particles = 400;  // 4 slices of 100 particles
  const SegregationMeasures m = measureSegregation(p);
  EXPECT_EQ(m.sliceFraction.size(), 4u);
  EXPECT_EQ(classifySegregation(m), "top");
  p.particles = 50;  // never fewer than 3
  EXPECT_EQ(measureSegregation(p).sliceFraction.size(), 3u);
  p.particles = 1e6;
  EXPECT_EQ(measureSegregation(p).sliceFraction.size(), 10u);
}

TEST(Segregation, DegenerateProfiles) {
  EXPECT_EQ(classifySegregation(makeProfile({}, 0)), "mixed");
  EXPECT_EQ(classifySegregation(profileOf([](int) { return 1.0; })), "mixed");  // one species only
  EXPECT_EQ(classifySegregation(profileOf([](int) { return 0.0; })), "mixed");
}

TEST(Segregation, ProfileOfState) {
  // species 1 dense on top of species 0: two layers of 4 particles each
  const Model model = test::glassAndBronze();
  State state;
  for (int k = 0; k < 8; ++k) {
    state.position.push_back({0, 0, k < 4 ? 1e-4 : 2.5e-4});
    state.radius.push_back(1e-4);
    state.invMass.push_back(1.0);
    state.species.push_back(k < 4 ? 0 : 1);
  }
  state.position.push_back({0, 0, 10.0});  // glued: ignored
  state.radius.push_back(1e-4);
  state.invMass.push_back(0.0);
  state.species.push_back(0);
  state.nParticles = 9;
  const ConcentrationProfile p = computeConcentrationProfile(model, state, 4);
  EXPECT_EQ(p.densest, 1);
  EXPECT_EQ(p.nBins(), 4);
  EXPECT_NEAR(p.bottom, 0.0, 1e-15);
  EXPECT_NEAR(p.binHeight, 3.5e-4 / 4, 1e-15);
  const double v = 4 * 4.0 / 3.0 * M_PI * 1e-12;
  EXPECT_NEAR(p.binVolume(1, 0), v, 1e-20);  // by centre height
  EXPECT_NEAR(p.binVolume(2, 1), v, 1e-20);
  EXPECT_DOUBLE_EQ(p.fraction(2, 1), 1.0);
  EXPECT_DOUBLE_EQ(p.fraction(3, 1), 0.0);  // empty bin
  EXPECT_DOUBLE_EQ(p.fraction(0, 1), 0.0);
  EXPECT_EQ(classifySegregation(p), "top");
}

}  // namespace
}  // namespace vibrobed::sim
