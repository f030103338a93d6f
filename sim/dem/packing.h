// Reproducible initial packing: radii drawn from truncated Gaussians, then non-overlapping
// random deposition (each particle dropped at the lowest of several random spots).
#pragma once
#include <string>
#include <vector>

#include "sim/model.h"
#include "sim/state.h"

namespace vibrobed::sim {

struct PackingOptions {
  bool layered = false;    // species in file order from the bottom up; else randomly mixed
  int candidates = 32;     // random (x, y) tries per particle, the lowest wins
  double gap = 1e-3;       // extra clearance as a fraction of the radius [-]
  Vec3 regionLo;           // deposition region [m] (inside rough-wall layers)
  Vec3 regionHi;           // [m]; regionHi.z is the lid
};

// Appends the mobile particles of every species to `state` (glued ones must already be there so
// that the deposit rests on nothing they overlap). Returns the number that did not fit below the lid.
int depositParticles(const Model& model, const PackingOptions& options, State& state);

// Appends one particle with the given properties (mass from density; invMass 0 when glued).
void appendParticle(State& state, const Vec3& position, double radius, double density, int species, bool glued);

}  // namespace vibrobed::sim
