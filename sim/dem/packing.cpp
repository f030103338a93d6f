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

// columns of a 2-D (x, y) grid holding the deposited particles, for the height search; each column
// is kept sorted by height so that a search reads it from the top down and stops below the reach,
// and holds the particles' positions and reach itself, read in sequence
struct ColumnGrid {
  struct Entry {
    double x, y, z, reach;  // reach: radius (1 + gap)
  };
  int nx, ny;
  double cell;
  std::vector<std::vector<Entry>> items;
  int index(double x, double y) const {
    int i = std::clamp(static_cast<int>(x / cell), 0, nx - 1), j = std::clamp(static_cast<int>(y / cell), 0, ny - 1);
    return j * nx + i;
  }
  // inserts a particle in its column's height order; a new particle is mostly near the top, so
  // this moves few entries
  void insert(const Vec3& p, double reach) {
    std::vector<Entry>& c = items[index(p.x, p.y)];
    c.push_back({p.x, p.y, p.z, reach});
    for (size_t a = c.size() - 1; a > 0 && c[a - 1].z > c[a].z; --a) std::swap(c[a - 1], c[a]);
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
  for (int i = 0; i < state.nParticles; ++i) grid.insert(state.position[i], state.radius[i] * (1 + options.gap));

  int failed = 0;
  for (const auto& [s, r] : pending) {
    const double clear = r * (1 + options.gap);
    const Vec3 lo = options.regionLo, hi = options.regionHi;
    if (2 * clear > hi.x - lo.x || 2 * clear > hi.y - lo.y) { ++failed; continue; }
    double bestZ = 1e300;
    Vec3 best;
    const double reachMax = clear + rMax * (1 + options.gap);
    for (int c = 0; c < options.candidates; ++c) {
      const double x = lo.x + clear + uniform(rng) * (hi.x - lo.x - 2 * clear);
      const double y = lo.y + clear + uniform(rng) * (hi.y - lo.y - 2 * clear);
      double z = lo.z + clear;
      const int ci = std::clamp(static_cast<int>(x / grid.cell), 0, grid.nx - 1);
      const int cj = std::clamp(static_cast<int>(y / grid.cell), 0, grid.ny - 1);
      // the particle rests on the highest support under it: z is the maximum over the particles in
      // horizontal reach. The columns within reach are read nearest first (the spot's own column
      // first, which sets z near the surface at once), each from its top down: a particle whose top
      // cannot reach z (p.z + reachMax <= z) ends the column, and once z reaches bestZ this spot
      // has lost. Both skip only particles that cannot change the outcome: the same packing as
      // reading every particle of the nine columns, in time linear in the particles instead of
      // quadratic (the 1.3 million beads of the impact preset: more than 10 min before, 15 s after).
      int order[9], nOrder = 0;
      double d2[9];
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int i2 = ci + di, j2 = cj + dj;
          if (i2 < 0 || j2 < 0 || i2 >= grid.nx || j2 >= grid.ny) continue;
          const double dx = std::max({0.0, i2 * grid.cell - x, x - (i2 + 1) * grid.cell});
          const double dy = std::max({0.0, j2 * grid.cell - y, y - (j2 + 1) * grid.cell});
          const double dist2 = (i2 == 0 || i2 == grid.nx - 1 || j2 == 0 || j2 == grid.ny - 1) ? 0 : dx * dx + dy * dy;
          if (dist2 >= reachMax * reachMax) continue;  // (edge columns also hold what lies beyond them)
          int k = nOrder++;
          for (; k > 0 && d2[k - 1] > dist2; --k) d2[k] = d2[k - 1], order[k] = order[k - 1];
          d2[k] = dist2, order[k] = j2 * grid.nx + i2;
        }
      for (int k = 0; k < nOrder && z < bestZ; ++k) {
        const std::vector<ColumnGrid::Entry>& column = grid.items[order[k]];
        for (auto it = column.rbegin(); it != column.rend(); ++it) {
          const ColumnGrid::Entry& p = *it;
          if (p.z + reachMax <= z) break;
          const double reach = (clear + p.reach);
          const double dh2 = (p.x - x) * (p.x - x) + (p.y - y) * (p.y - y);
          if (dh2 >= reach * reach) continue;
          z = std::max(z, p.z + std::sqrt(reach * reach - dh2));  // rests on it
        }
      }
      if (z < bestZ) { bestZ = z; best = {x, y, z}; }
    }
    if (bestZ + clear > options.regionHi.z) { ++failed; continue; }
    appendParticle(state, best, r, model.species[s].density, s, false);
    grid.insert(best, r * (1 + options.gap));
  }
  return failed;
}

}  // namespace vibrobed::sim
