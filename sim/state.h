// The evolving State (STYLE.md §2): one array per quantity, each with unit, shape and writer.
#pragma once
#include <cstdint>
#include <vector>

#include "sim/gas/gas_state.h"
#include "sim/vec3.h"

namespace vibrobed::sim {

struct State {
  double time = 0;                  // t [s] step
  long long step = 0;               // particle steps taken [-] step

  // particles, mobile first then glued (fixed to the box); index order changes on re-sort.
  int nParticles = 0;               // all particles, mobile + glued
  std::vector<Vec3> position;       // [m] (nParticles) integrate, box frame
  std::vector<Vec3> velocity;       // [m/s] (nParticles) integrate, box frame
  std::vector<Vec3> angularVelocity;  // [rad/s] (nParticles) integrate
  std::vector<Vec3> force;          // [N] (nParticles) contacts, walls, body, drag
  std::vector<Vec3> torque;         // [N m] (nParticles) contacts, walls
  std::vector<double> radius;       // [m] (nParticles) compile
  std::vector<double> invMass;      // [1/kg] (nParticles) compile; 0 for glued particles
  std::vector<double> invInertia;   // [1/(kg m^2)] (nParticles) compile; 5/(2 m R^2), 0 glued
  std::vector<std::int32_t> species;  // (nParticles) compile
  std::vector<std::int32_t> id;     // persistent particle id (nParticles) compile; survives re-sorts

  bool intruderReleased = false;    // the intruder got its velocity (Model::intruder) step

  GasState gas;
};

}  // namespace vibrobed::sim
