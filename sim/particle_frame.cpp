// The particle frame and the moving wall planes (thesis §2.3, eq. 2.10 with the wall velocity).
#include "sim/particle_frame.h"

#include <cmath>

namespace vibrobed::sim {

BoxMotion particleFrameAt(const Model& model, double t) {
  if (model.frameFixed) return {model.vibration.amplitude, 0, 0};
  return boxMotionAt(model.vibration, t);  // eqs. 2.22-2.23 and the acceleration of eq. 2.1
}

namespace {
// the plane's displacement s (z_box(t) - A) and velocity s v_box(t) along z
void planeShift(const Plane& p, const BoxMotion& box, double A, double& offset, Vec3& velocity) {
  offset = p.offset + p.normal.z * p.motion * (box.z - A);  // dot(n, x + d e_z) >= offset + n_z d
  velocity = {0, 0, p.motion * box.v};
}
}  // namespace

void planeMotionsAt(const Model& model, double t, PlaneMotions& out) {
  const size_t n = model.planes.size();
  out.offset.resize(n);
  out.velocity.resize(n);
  const BoxMotion box = boxMotionAt(model.vibration, t);
  for (size_t k = 0; k < n; ++k) planeShift(model.planes[k], box, model.vibration.amplitude, out.offset[k], out.velocity[k]);
}

double planeOffsetAt(const Model& model, const Plane& p, double t) {
  if (p.motion == 0) return p.offset;
  double offset;
  Vec3 velocity;
  planeShift(p, boxMotionAt(model.vibration, t), model.vibration.amplitude, offset, velocity);
  return offset;
}

}  // namespace vibrobed::sim
