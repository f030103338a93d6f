// Initial packing (issue: species and packing): truncated-Gaussian radii, random deposition.
#include "sim/dem/packing.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace vibrobed::sim {

void appendParticle(State& state, const Vec3& position, double radius, double density, int species, bool glued) {
  const double mass = density * 4.0 / 3.0 * M_PI * radius * radius * radius;
  state.position.push_back(position);
  state.velocity.push_back({});
  state.angularVelocity.push_back({});
  state.force.push_back({});
  state.torque.push_back({});
  state.radius.push_back(radius);
  state.invMass.push_back(glued ? 0.0 : 1.0 / mass);
  state.invInertia.push_back(glued ? 0.0 : 1.0 / (0.4 * mass * radius * radius));
  state.species.push_back(species);
  state.id.push_back(state.nParticles);
  ++state.nParticles;
}

namespace {

// columns of a 2-D (x, y) grid holding the deposited particles, for the height search
struct ColumnGrid {
  int nx, ny;
  double cell;
  std::vector<std::vector<int>> items;
  int index(double x, double y) const {
    int i = std::clamp(static_cast<int>(x / cell), 0, nx - 1), j = std::clamp(static_cast<int>(y / cell), 0, ny - 1);
    return j * nx + i;
  }
};

}  // namespace

int depositParticles(const Model& model, const PackingOptions& options, State& state) {
  std::mt19937_64 rng(model.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  // radii per species, truncated Gaussian (redrawn until inside [radiusMin, radiusMax])
  std::vector<std::pair<int, double>> pending;
  double rMax = 0;
  for (int s = 0; s < model.nSpecies; ++s) {
    const Species& sp = model.species[s];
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
  // nothing to deposit (hand-placed particles, gas-only scenes): without particles rMax is 0 and the
  // column grid below would be 3000 x 3000 empty cells, 0.2 s of page faults per compiled scene
  if (pending.empty()) return 0;
  for (int i = 0; i < state.nParticles; ++i) rMax = std::max(rMax, state.radius[i]);

  const Vec3 L = model.box.size;
  ColumnGrid grid;
  grid.cell = 2 * rMax;
  // columns of at least 2 R_max, at most 3000 per side (a wide box of tiny beads)
  grid.nx = static_cast<int>(std::clamp(L.x / grid.cell, 1.0, 3000.0));
  grid.ny = static_cast<int>(std::clamp(L.y / grid.cell, 1.0, 3000.0));
  grid.cell = std::max(L.x / grid.nx, L.y / grid.ny);
  grid.items.assign(grid.nx * grid.ny, {});
  for (int i = 0; i < state.nParticles; ++i) grid.items[grid.index(state.position[i].x, state.position[i].y)].push_back(i);

  int failed = 0;
  for (const auto& [s, r] : pending) {
    const double clear = r * (1 + options.gap);
    const Vec3 lo = options.regionLo, hi = options.regionHi;
    if (2 * clear > hi.x - lo.x || 2 * clear > hi.y - lo.y) { ++failed; continue; }
    double bestZ = 1e300;
    Vec3 best;
    for (int c = 0; c < options.candidates; ++c) {
      const double x = lo.x + clear + uniform(rng) * (hi.x - lo.x - 2 * clear);
      const double y = lo.y + clear + uniform(rng) * (hi.y - lo.y - 2 * clear);
      double z = lo.z + clear;
      const int ci = std::clamp(static_cast<int>(x / grid.cell), 0, grid.nx - 1);
      const int cj = std::clamp(static_cast<int>(y / grid.cell), 0, grid.ny - 1);
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int i2 = ci + di, j2 = cj + dj;
          if (i2 < 0 || j2 < 0 || i2 >= grid.nx || j2 >= grid.ny) continue;
          for (int other : grid.items[j2 * grid.nx + i2]) {
            const Vec3& p = state.position[other];
            const double reach = (clear + state.radius[other] * (1 + options.gap));
            const double dh2 = (p.x - x) * (p.x - x) + (p.y - y) * (p.y - y);
            if (dh2 >= reach * reach) continue;
            z = std::max(z, p.z + std::sqrt(reach * reach - dh2));  // rests on `other`
          }
        }
      if (z < bestZ) { bestZ = z; best = {x, y, z}; }
    }
    if (bestZ + clear > options.regionHi.z) { ++failed; continue; }
    appendParticle(state, best, r, model.species[s].density, s, false);
    grid.items[grid.index(best.x, best.y)].push_back(state.nParticles - 1);
  }
  return failed;
}

}  // namespace vibrobed::sim
