// Per-stage wall-clock timings filled by step() (Box2D's b2Profile). Read by GUI, stats, bench.
#pragma once

namespace vibrobed::sim {

struct Profile {
  // accumulated seconds since the last reset
  double neighborList = 0;
  double contacts = 0;      // particle-particle contacts, eqs. 2.2-2.9
  double walls = 0;         // particle-wall contacts, eq. 2.10
  double bodyForces = 0;
  double drag = 0;          // eqs. 2.11-2.13
  double integrate = 0;     // eqs. 2.15-2.17
  double voidFraction = 0;  // eq. 2.14
  double gas = 0;           // eqs. 2.25-2.38
  double check = 0;
  double total = 0;
  long long steps = 0;      // particle steps in the accumulation
  long long rebuilds = 0;   // neighbor list builds
  long long gasSteps = 0;
  void reset() { *this = Profile{}; }
};

}  // namespace vibrobed::sim
