// Shared test helpers: inline TOML scenes (MuJoCo style) and hand-placed particles.
#pragma once
#include <string>

#include "sim/dem/packing.h"
#include "sim/scene/compile_scene.h"
#include "sim/step.h"

namespace vibrobed::test {

inline sim::Compiled compileInline(const std::string& toml) { return sim::compileScene(sim::parseScene(toml, "inline.toml")); }

// Places one mobile particle of species `s` (mass from the species density).
inline int addParticle(sim::Compiled& c, const sim::Vec3& x, const sim::Vec3& v, double radius, int s = 0) {
  sim::appendParticle(c.state, x, radius, c.model.species[s].density, s, false);
  c.state.velocity.back() = v;
  return c.state.nParticles - 1;
}

// A bare two-species model for the analysis tests: species 0 glass, species 1 bronze (the densest).
inline sim::Model glassAndBronze() {
  sim::Model model;
  model.nSpecies = 2;
  model.species.resize(2);
  model.species[0].name = "glass", model.species[0].density = 2525;
  model.species[1].name = "bronze", model.species[1].density = 8900;
  return model;
}

// Index of the particle with persistent id `id` (memory order changes on re-sorts).
inline int indexOf(const sim::State& s, int id) {
  for (int i = 0; i < s.nParticles; ++i)
    if (s.id[i] == id) return i;
  return -1;
}

}  // namespace vibrobed::test
