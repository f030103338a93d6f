// sim/dem/packing.cpp: the deposit reads each column from its top down and stops where nothing
// can reach; it must give the packing of reading every particle of the nine columns (checked bit
// for bit against that plain search, written out below), in time linear in the particles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "support/cpu_time.h"
#include "support/fixture.h"

using namespace vibrobed;

namespace {

// The deposit as first written (sessions 1-18): every particle of the 3 x 3 columns around a spot
// is read. Quadratic in the particles of a column; the reference for the faster search.
int plainDeposit(const sim::Model& model, const sim::PackingOptions& options, sim::State& state) {
  std::mt19937_64 rng(model.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<std::pair<int, double>> pending;
  double rMax = 0;
  for (int s = 0; s < model.nSpecies; ++s) {
    const sim::Species& sp = model.species[s];
    std::normal_distribution<double> gauss(sp.radius, sp.radiusSigma > 0 ? sp.radiusSigma : 1.0);
    for (int k = 0; k < sp.count; ++k) {
      double r = sp.radius;
      if (sp.radiusSigma > 0) {
        do r = gauss(rng); while (r < sp.radiusMin || r > sp.radiusMax);
      }
      pending.push_back({s, r});
      rMax = std::max(rMax, r);
    }
  }
  if (!options.layered) std::shuffle(pending.begin(), pending.end(), rng);
  if (pending.empty()) return 0;
  for (int i = 0; i < state.nParticles; ++i) rMax = std::max(rMax, state.radius[i]);
  const sim::Vec3 L = model.box.size;
  double cell = 2 * rMax;
  const int nx = static_cast<int>(std::clamp(L.x / cell, 1.0, 3000.0)), ny = static_cast<int>(std::clamp(L.y / cell, 1.0, 3000.0));
  cell = std::max(L.x / nx, L.y / ny);
  std::vector<std::vector<int>> items(nx * ny);
  auto index = [&](double x, double y) {
    return std::clamp(static_cast<int>(y / cell), 0, ny - 1) * nx + std::clamp(static_cast<int>(x / cell), 0, nx - 1);
  };
  for (int i = 0; i < state.nParticles; ++i) items[index(state.position[i].x, state.position[i].y)].push_back(i);
  int failed = 0;
  for (const auto& [s, r] : pending) {
    const double clear = r * (1 + options.gap);
    const sim::Vec3 lo = options.regionLo, hi = options.regionHi;
    if (2 * clear > hi.x - lo.x || 2 * clear > hi.y - lo.y) { ++failed; continue; }
    double bestZ = 1e300;
    sim::Vec3 best;
    for (int c = 0; c < options.candidates; ++c) {
      const double x = lo.x + clear + uniform(rng) * (hi.x - lo.x - 2 * clear);
      const double y = lo.y + clear + uniform(rng) * (hi.y - lo.y - 2 * clear);
      double z = lo.z + clear;
      const int ci = std::clamp(static_cast<int>(x / cell), 0, nx - 1), cj = std::clamp(static_cast<int>(y / cell), 0, ny - 1);
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int i2 = ci + di, j2 = cj + dj;
          if (i2 < 0 || j2 < 0 || i2 >= nx || j2 >= ny) continue;
          for (int other : items[j2 * nx + i2]) {
            const sim::Vec3& p = state.position[other];
            const double reach = clear + state.radius[other] * (1 + options.gap);
            const double dh2 = (p.x - x) * (p.x - x) + (p.y - y) * (p.y - y);
            if (dh2 >= reach * reach) continue;
            z = std::max(z, p.z + std::sqrt(reach * reach - dh2));
          }
        }
      if (z < bestZ) bestZ = z, best = {x, y, z};
    }
    if (bestZ + clear > options.regionHi.z) { ++failed; continue; }
    sim::appendParticle(state, best, r, model.species[s].density, s, false);
    items[index(best.x, best.y)].push_back(state.nParticles - 1);
  }
  return failed;
}

std::string twoSpecies(const std::string& box, int bronze, int glass, double sigma) {
  char buf[1024];
  std::snprintf(buf, sizeof buf, R"(
[box]
size = %s
[[species]]
name = "bronze"
density = 8900
radius = 55e-6
radius_sigma = %g
count = %d
[[species]]
name = "glass"
density = 2525
radius = 40e-6
radius_sigma = %g
count = %d
)", box.c_str(), sigma, bronze, sigma, glass);
  return buf;
}

// the deposit and the plain search from the same model and starting particles: expects every
// particle at the same place
void expectSamePacking(const sim::Model& model, const sim::PackingOptions& options, const sim::State& start, const char* what) {
  sim::State fast = start, plain = start;
  const int failedFast = sim::depositParticles(model, options, fast), failedPlain = plainDeposit(model, options, plain);
  EXPECT_EQ(failedFast, failedPlain) << what;
  ASSERT_EQ(fast.nParticles, plain.nParticles) << what;
  int differ = 0;
  for (int i = 0; i < fast.nParticles; ++i)
    differ += fast.position[i].x != plain.position[i].x || fast.position[i].y != plain.position[i].y ||
              fast.position[i].z != plain.position[i].z || fast.radius[i] != plain.radius[i];
  std::printf("%s: %d particles (%d did not fit), %d placed differently from the plain search\n", what, fast.nParticles,
              failedFast, differ);
  EXPECT_EQ(differ, 0) << what;
}

sim::PackingOptions wholeBox(const sim::Model& m) {
  sim::PackingOptions o;
  o.regionHi = m.box.size;
  return o;
}

}  // namespace

TEST(Packing, SameAsReadingEveryParticleOfTheColumns) {
  {  // a mixed polydisperse bed in a 3-D box
    sim::Compiled c = test::compileInline(twoSpecies("[1.65e-3, 0.65e-3, 4e-3]", 300, 900, 7.5e-6));
    expectSamePacking(c.model, wholeBox(c.model), sim::State{}, "mixed, 1.65 x 0.65 mm");
  }
  {  // layered, monodisperse, in a pseudo-2-D box one column deep, filled past its lid
    sim::Compiled c = test::compileInline(twoSpecies("[3e-3, 0.12e-3, 1.2e-3]", 60, 90, 0));
    c.model.species[0].count = 600, c.model.species[1].count = 900;  // more than fit below the lid
    sim::PackingOptions o = wholeBox(c.model);
    o.layered = true;
    o.candidates = 8;
    expectSamePacking(c.model, o, sim::State{}, "layered, one column deep, over-full");
  }
  {  // on glued particles: a rough floor and a rough side wall, also outside the region
    sim::Compiled c = test::compileInline(twoSpecies("[2e-3, 0.5e-3, 3e-3]", 200, 600, 5e-6));
    sim::State start;
    for (double x = 0; x < 2e-3; x += 0.09e-3)
      for (double y = 0.05e-3; y < 0.5e-3; y += 0.1e-3) sim::appendParticle(start, {x, y, 0.03e-3 * (1 + std::sin(1e4 * x))}, 50e-6, 2525, 1, true);
    for (double z = 0; z < 3e-3; z += 0.1e-3) sim::appendParticle(start, {-0.02e-3, 0.25e-3, z}, 60e-6, 2525, 1, true);
    sim::PackingOptions o = wholeBox(c.model);
    o.regionLo = {0.05e-3, 0, 0.1e-3};
    expectSamePacking(c.model, o, start, "on a glued rough floor and wall");
  }
}

// 200,000 beads in a pseudo-2-D box 24 columns wide, 4 deep: the plain search read every bead of
// a spot's columns (about 19,000 at the end) for each of the 32 spots; the impact preset's 1.3
// million beads had not finished after 10 minutes that way. Reading from the top it is linear.
TEST(Packing, DepositTimeIsLinearInTheParticles) {
  double seconds[2];
  const int counts[2] = {25000, 200000};
  for (int k = 0; k < 2; ++k) {
    sim::Compiled c = test::compileInline(twoSpecies("[0.012, 2e-3, 2.5]", 0, 0, 0));
    c.model.species[1].count = counts[k];
    c.model.species[1].radius = c.model.species[1].radiusMin = c.model.species[1].radiusMax = 0.25e-3;
    sim::State state;
    const double t0 = vibrobed::test::cpuSeconds();
    EXPECT_EQ(sim::depositParticles(c.model, wholeBox(c.model), state), 0);
    seconds[k] = vibrobed::test::cpuSeconds() - t0;
    double top = 0;
    for (int i = 0; i < state.nParticles; ++i) top = std::max(top, state.position[i].z);
    std::printf("%d beads of r = 0.25 mm in 12 x 2 mm: deposited in %.3f s of CPU, %.3g beads/s, bed top %.3f m\n", counts[k],
                seconds[k], counts[k] / seconds[k], top);
  }
  // eight times the beads: about eight times the time when linear, 64 times when quadratic. Measured
  // 12-16 on cores shared with four other runs (the CPU time per bead varied up to 2.4-fold between
  // sizes there, from the caches the other runs share); the bound lies between that and 64.
  std::printf("time ratio for 8 x the beads: %.2f (linear 8, quadratic 64)\n", seconds[1] / seconds[0]);
  EXPECT_LT(seconds[1] / seconds[0], 32.0);
}
