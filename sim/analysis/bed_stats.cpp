// Bed statistics (thesis ch. 4): energies, mean height per species, h_rel = <h_bronze> - <h_glass>.
#include "sim/analysis/bed_stats.h"

#include <algorithm>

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

BedStats computeBedStats(const Model& model, const State& state) {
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
  return b;
}

}  // namespace vibrobed::sim
