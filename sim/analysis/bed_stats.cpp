// Bed statistics (thesis ch. 4): energies, mean height per species, h_rel = <h_bronze> - <h_glass>.
#include "sim/analysis/bed_stats.h"

#include <algorithm>
#include <cmath>

#include "sim/particle_frame.h"

namespace vibrobed::sim {

// the bed's species only: an intruder (thesis ch. 6) is not part of the bed
int densestSpecies(const Model& m) {
  int best = 0;
  for (int s = 1; s < m.nSpecies; ++s)
    if (!m.isIntruder(s) && m.species[s].density > m.species[best].density) best = s;
  return best;
}

int lightestSpecies(const Model& m) {
  int best = 0;
  for (int s = 1; s < m.nSpecies; ++s)
    if (!m.isIntruder(s) && m.species[s].density < m.species[best].density) best = s;
  return best;
}

namespace {

// BedStats::granularTemperature and temperatureRatioLocal: two passes over the bed particles, the
// first for the cells' mass-averaged velocity, the second for the fluctuations about it.
void granularTemperatures(const Model& model, const State& state, BedStats& b) {
  b.granularTemperature.assign(model.nSpecies, 0.0);
  b.temperatureRatioLocal = 0;
  double xMin = 1e300, xMax = -1e300, zMin = 1e300, zMax = -1e300, diameterSum = 0;
  int n = 0;
  auto inBed = [&](int i) {  // a non-finite particle (a run about to stop unstable) has no cell
    return state.invMass[i] != 0 && !model.isIntruder(state.species[i]) && std::isfinite(state.position[i].x) &&
           std::isfinite(state.position[i].z);
  };
  for (int i = 0; i < state.nParticles; ++i) {
    if (!inBed(i)) continue;
    xMin = std::min(xMin, state.position[i].x), xMax = std::max(xMax, state.position[i].x);
    zMin = std::min(zMin, state.position[i].z), zMax = std::max(zMax, state.position[i].z);
    diameterSum += 2 * state.radius[i];
    ++n;
  }
  if (n < 2) return;
  const double cell = temperatureCellDiameters * diameterSum / n;
  constexpr double maxCellsPerAxis = 1024;  // a particle flung far away must not allocate without bound
  const int nx = int(std::min(maxCellsPerAxis, (xMax - xMin) / cell + 1));
  const int nz = int(std::min(maxCellsPerAxis, (zMax - zMin) / cell + 1));
  const size_t nCells = size_t(nx) * nz, ns = size_t(model.nSpecies);
  std::vector<double> mass(nCells, 0.0);
  std::vector<Vec3> momentum(nCells, Vec3{0, 0, 0});
  std::vector<int> members(nCells, 0);
  auto cellOf = [&](int i) {
    const int cx = int(std::min(double(nx - 1), (state.position[i].x - xMin) / cell));
    const int cz = int(std::min(double(nz - 1), (state.position[i].z - zMin) / cell));
    return size_t(cz) * nx + cx;
  };
  for (int i = 0; i < state.nParticles; ++i) {
    if (!inBed(i)) continue;
    const size_t c = cellOf(i);
    const double m = 1.0 / state.invMass[i];
    mass[c] += m;
    momentum[c] = momentum[c] + m * state.velocity[i];
    ++members[c];
  }
  std::vector<double> sum(nCells * ns, 0.0);  // sum of |v - u|^2 per cell and species
  std::vector<int> counted(nCells * ns, 0);
  for (int i = 0; i < state.nParticles; ++i) {
    if (!inBed(i)) continue;
    const size_t c = cellOf(i);
    if (members[c] < 2) continue;
    sum[c * ns + state.species[i]] += norm2(state.velocity[i] - (1.0 / mass[c]) * momentum[c]);
    ++counted[c * ns + state.species[i]];
  }
  for (size_t s = 0; s < ns; ++s) {
    double total = 0;
    int count = 0;
    for (size_t c = 0; c < nCells; ++c) total += sum[c * ns + s], count += counted[c * ns + s];
    b.granularTemperature[s] = count ? total / (3.0 * count) : 0.0;
  }
  if (!hasTwoDensities(model)) return;
  const size_t d = size_t(densestSpecies(model)), l = size_t(lightestSpecies(model));
  double top = 0, bottom = 0;
  for (size_t c = 0; c < nCells; ++c) {
    const int nd = counted[c * ns + d], nl = counted[c * ns + l];
    if (nd == 0 || nl == 0) continue;
    top += members[c] * sum[c * ns + d] / nd;
    bottom += members[c] * sum[c * ns + l] / nl;
  }
  if (bottom > 0) b.temperatureRatioLocal = top / bottom;
}

}  // namespace

BedStats computeBedStats(const Model& model, const State& state, bool temperatures) {
  BedStats b;
  const BoxMotion box = particleFrameAt(model, state.time);  // the bottom plate (the particle frame) in the lab
  b.time = state.time;
  b.boxZ = box.z;
  b.meanHeight.assign(model.nSpecies, 0.0);
  std::vector<int> count(model.nSpecies, 0);
  std::vector<double> heights;
  heights.reserve(state.nParticles);
  double lowest = 1e300;
  for (int i = 0; i < state.nParticles; ++i) {
    if (state.invMass[i] == 0) continue;
    const double m = 1.0 / state.invMass[i];
    const Vec3 vLab = state.velocity[i] + Vec3{0, 0, box.v};
    b.kineticEnergy += 0.5 * m * norm2(vLab);
    b.rotationalEnergy += 0.5 * norm2(state.angularVelocity[i]) / state.invInertia[i];
    const double z = state.position[i].z;
    b.meanHeight[state.species[i]] += z;
    ++count[state.species[i]];
    if (model.isIntruder(state.species[i])) continue;
    heights.push_back(z);
    lowest = std::min(lowest, z - state.radius[i]);
  }
  for (int s = 0; s < model.nSpecies; ++s) b.meanHeight[s] = count[s] ? b.meanHeight[s] / count[s] : 0;
  b.hRel = b.meanHeight[densestSpecies(model)] - b.meanHeight[lightestSpecies(model)];
  if (!heights.empty()) {
    const size_t top = std::max<size_t>(1, heights.size() / 20);
    std::nth_element(heights.begin(), heights.end() - top, heights.end());
    double sum = 0;
    for (size_t k = heights.size() - top; k < heights.size(); ++k) sum += heights[k];
    b.bedHeight = sum / top;
    b.bedBottom = std::max(0.0, lowest);
  }
  if (temperatures) granularTemperatures(model, state, b);
  return b;
}

}  // namespace vibrobed::sim
