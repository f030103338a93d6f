// The frame the particles are integrated in (thesis §2.1, §2.3): the frame of the bottom plate.
// In a rigid box (and with a vibrating piston) it follows z_box(t) (eqs. 2.22-2.23) and the body
// force is m (g - a_box(t)) (eq. 2.1); when the bottom plate is fixed in the lab (gas.moving_walls =
// "top" | "none") it rests at the lab height A and the body force is m g. Walls that move relative
// to it (Plane::motion) are bodies of infinite mass with their own velocity (eq. 2.10).
#pragma once
#include <cmath>
#include <vector>

#include "sim/model.h"
#include "sim/vibration.h"
#include "sim/workspace.h"

namespace vibrobed::sim {

// lab position of the particle frame's z = 0, its velocity and acceleration at time t
// (boxMotionAt(t) unless the bottom plate is fixed in the lab: {A, 0, 0})
BoxMotion particleFrameAt(const Model& model, double t);

// the planes at one time (offsets and velocities in the particle frame), evaluated once per step
void planeMotionsAt(const Model& model, double t, PlaneMotions& out);

// the offset of plane p at time t in the particle frame [m] (== Plane::offset when it does not move)
double planeOffsetAt(const Model& model, const Plane& p, double t);

// how far a moving z-normal plane reaches towards the particles beyond its rest offset over the
// stroke: |n_z| A for a moving plane, 0 otherwise [m] (wall list and guard)
inline double planeReach(const Model& model, const Plane& p) {
  return p.motion == 0 ? 0.0 : std::fabs(p.normal.z * p.motion) * model.vibration.amplitude;
}

}  // namespace vibrobed::sim
