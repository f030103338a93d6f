// Tests the per-species granular temperature of sim/analysis/bed_stats.cpp: exact values for a
// hand-built cell, Galilean invariance, the left-out cases, and Maxwellian species at known temperatures.
#include "sim/analysis/bed_stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "support/fixture.h"

namespace vibrobed::sim {
namespace {

void add(State& s, Vec3 x, Vec3 v, double mass, int species, double radius = 1e-4) {
  s.position.push_back(x);
  s.velocity.push_back(v);
  s.angularVelocity.push_back({0, 0, 0});
  s.radius.push_back(radius);
  s.invMass.push_back(mass > 0 ? 1.0 / mass : 0.0);
  s.invInertia.push_back(mass > 0 ? 1.0 / (0.4 * mass * radius * radius) : 0.0);
  s.species.push_back(species);
  s.nParticles = int(s.position.size());
}

TEST(BedStats, GranularTemperatureOfOneCellIsExact) {
  const Model model = test::glassAndBronze();
  for (const Vec3 bulk : {Vec3{0, 0, 0}, Vec3{5, -1, 3}}) {  // the cell's mean velocity drops out
    State s;
    add(s, {1e-4, 0, 1e-4}, bulk + Vec3{1, 0, 0}, 1.0, 0);
    add(s, {2e-4, 0, 1e-4}, bulk + Vec3{-1, 0, 0}, 1.0, 0);
    add(s, {1e-4, 0, 2e-4}, bulk + Vec3{0, 0, 2}, 3.0, 1);
    add(s, {2e-4, 0, 2e-4}, bulk + Vec3{0, 0, -2}, 3.0, 1);
    add(s, {5e-3, 0, 5e-3}, {0, 0, 0}, 1.0, 0);     // alone in its cell (cells 8e-4 wide): left out
    add(s, {0, 0, 0}, {100, 0, 0}, 0.0, 0);         // glued wall particle: not part of the bed
    add(s, {1e6, 0, -1e6}, {0, 0, 0}, 1.0, 1);      // flung far away: capped cells, alone in its cell
    const BedStats b = computeBedStats(model, s);
    ASSERT_EQ(b.granularTemperature.size(), 2u);
    EXPECT_NEAR(b.granularTemperature[0], 2.0 / 6.0, 1e-12);  // (1 + 1) / (3 * 2)
    EXPECT_NEAR(b.granularTemperature[1], 8.0 / 6.0, 1e-12);  // (4 + 4) / (3 * 2)
    EXPECT_NEAR(b.temperatureRatioLocal, 4.0, 1e-12);         // bronze (densest) over glass, one shared cell
  }
}

TEST(BedStats, GranularTemperatureUsesTheMassAveragedCellVelocity) {
  const Model model = test::glassAndBronze();
  State s;
  add(s, {1e-4, 0, 1e-4}, {1, 0, 0}, 1.0, 0);
  add(s, {2e-4, 0, 1e-4}, {0, 0, 0}, 3.0, 1);  // u = (1/4, 0, 0)
  const BedStats b = computeBedStats(model, s);
  EXPECT_NEAR(b.granularTemperature[0], 0.75 * 0.75 / 3, 1e-12);
  EXPECT_NEAR(b.granularTemperature[1], 0.25 * 0.25 / 3, 1e-12);
}

TEST(BedStats, GranularTemperatureLeavesOutTheIntruder) {
  Model model = test::glassAndBronze();
  model.intruder.enabled = true;
  model.intruder.species = 1;
  State s;
  add(s, {1e-4, 0, 1e-4}, {1, 0, 0}, 1.0, 0);
  add(s, {2e-4, 0, 1e-4}, {-1, 0, 0}, 1.0, 0);
  add(s, {1.5e-4, 0, 1.5e-4}, {0, 0, 50}, 1000.0, 1);  // would shift the cell's mean velocity
  const BedStats b = computeBedStats(model, s);
  EXPECT_NEAR(b.granularTemperature[0], 1.0 / 3.0, 1e-12);
  EXPECT_EQ(b.granularTemperature[1], 0.0);
}

// Two species at one temperature T (energy equipartition), masses 1 : 3.5, each 8e-4 m cell with
// its own mean flow of ~10 m/s (7 thermal speeds): theta_s = T / m_s, less the 1/N share of a
// cell's own mean (~0.3 % at ~400 particles per cell).
TEST(BedStats, MaxwellianSpeciesGiveTheirTemperaturesInAMovingBed) {
  const Model model = test::glassAndBronze();
  const double T = 2e-9, m[2] = {1e-9, 3.5e-9}, cell = 8e-4;  // 4 diameters of 2e-4 m
  State s;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> whichCell(0, 9);
  std::uniform_real_distribution<double> inCell(0.2, 0.8);  // away from the cell borders
  for (int k = 0; k < 40000; ++k) {
    const int sp = k % 4 == 0 ? 1 : 0;
    std::normal_distribution<double> c(0, std::sqrt(T / m[sp]));
    const int cx = whichCell(rng), cz = whichCell(rng);
    const double fx = k == 0 ? 0.2 : inCell(rng), fz = k == 0 ? 0.2 : inCell(rng);  // the grid starts at 0.2 cell
    const Vec3 flow{10 * std::sin(1.3 * cx + 0.7 * cz), 0, 10 * std::cos(0.9 * cx - 1.1 * cz)};
    add(s, {(cx + fx) * cell, 0, (cz + fz) * cell}, flow + Vec3{c(rng), c(rng), c(rng)}, m[sp], sp);
  }
  const BedStats b = computeBedStats(model, s);
  const double expected0 = T / m[0], expected1 = T / m[1];
  std::printf("theta glass %.4g (T/m %.4g), bronze %.4g (T/m %.4g) m^2/s^2, ratio %.3f (mass ratio 3.5)\n",
              b.granularTemperature[0], expected0, b.granularTemperature[1], expected1,
              b.granularTemperature[0] / b.granularTemperature[1]);
  EXPECT_NEAR(b.granularTemperature[0] / expected0, 1.0, 0.02);
  EXPECT_NEAR(b.granularTemperature[1] / expected1, 1.0, 0.02);
  EXPECT_NEAR(b.temperatureRatioLocal, m[0] / m[1], 0.02 * m[0] / m[1]);  // equipartition: theta_d / theta_l = m_l / m_d
}

// Hot glass at the top, cold bronze below, each at its own place: the species means differ by 100x,
// but where the two share cells they are equally agitated, and the local ratio says so.
TEST(BedStats, LocalTemperatureRatioComparesTheSpeciesWhereTheyMeet) {
  const Model model = test::glassAndBronze();
  const double cell = 8e-4;
  State s;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> inCell(0.2, 0.8);
  for (int k = 0; k < 20000; ++k) {
    // rows 0-1: bronze only (sigma 0.1); row 2: both (sigma 1); rows 3-4: glass only (sigma 10)
    const int row = k % 5, sp = row < 2 ? 1 : row > 2 ? 0 : (k / 20) % 2;
    const double sigma = row < 2 ? 0.1 : row > 2 ? 10.0 : 1.0;
    std::normal_distribution<double> c(0, sigma);
    const double fx = k == 0 ? 0.2 : inCell(rng), fz = k == 0 ? 0.2 : inCell(rng);
    add(s, {((k / 5) % 4 + fx) * cell, 0, (row + fz) * cell}, {c(rng), c(rng), c(rng)}, sp ? 3.5e-9 : 1e-9, sp);
  }
  const BedStats b = computeBedStats(model, s);
  std::printf("species means: bronze %.3g, glass %.3g m^2/s^2 (ratio %.4f); local ratio %.3f\n", b.granularTemperature[1],
              b.granularTemperature[0], b.granularTemperature[1] / b.granularTemperature[0], b.temperatureRatioLocal);
  EXPECT_LT(b.granularTemperature[1] / b.granularTemperature[0], 0.05);
  EXPECT_NEAR(b.temperatureRatioLocal, 1.0, 0.1);
}

}  // namespace
}  // namespace vibrobed::sim
