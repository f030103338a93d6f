// The first-order integration (thesis eqs. 2.15-2.17) eight particles at a time in AVX-512 lanes
// (sim/dem/integrate_avx512.cpp), chosen with the pair passes (Workspace::wideContacts). The same
// IEEE operations in the same order as integrateParticles (no fused multiply-add), so positions
// and velocities are bit-identical; the displacement bounds are the same minima and maxima.
//
// Raw arrays, as in sim/dem/contacts_wide.h: the AVX-512 translation unit shares no inline function
// with the rest of the library.
#pragma once

namespace vibrobed::sim {

struct IntegrateArrays {
  double* position;               // (x, y, z) per particle
  double* velocity;
  double* angularVelocity;
  const double* force;
  const double* torque;
  const double* invMass;          // per particle
  const double* invInertia;
  const double* positionAtBuild;  // (x, y, z): pair list
  const double* wallPositionAtBuild;  // (x, y, z): wall list
  double dt = 0;
  int begin = 0, end = 0;         // the particles of this call
  int skip = -1;                  // integrated but left out of the bounds (the intruder), -1: none
};

// Per-component bounds of x - positionAtBuild and the largest squared displacements, as
// DisplacementBounds (sim/dem/neighbor_list.h) accumulates them, starting from zero.
struct WideBounds {
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  double pair2 = 0, wall2 = 0;
};

WideBounds integrateAvx512(const IntegrateArrays& a);

// force = m g (0 for glued particles, invMass 0) and torque = 0 for particles [begin, end), as
// clearForcesAddBody in sim/dem/contacts.cpp
void bodyForcesAvx512(double* force, double* torque, const double* invMass, const double g[3], int begin, int end);

}  // namespace vibrobed::sim
