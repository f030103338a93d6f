// Cameras: the orthographic front view (through the front glass, looking along +y) and an
// orbiting perspective view around the box centre. Column-major 4x4 matrices, as GL wants.
#pragma once
#include <array>

namespace vibrobed::render {

using Mat4 = std::array<float, 16>;  // column-major
using Vec3f = std::array<float, 3>;

enum class CameraMode { Front, Orbit };

struct Camera {
  CameraMode mode = CameraMode::Front;
  float yaw = 0.6f;       // orbit: angle about z from the front view [rad]
  float pitch = 0.35f;    // orbit: elevation [rad]
  float zoom = 1.0f;      // > 1 magnifies
  float fovY = 0.6f;      // orbit: vertical field of view [rad]
  float margin = 0.06f;   // front: free border around the box, fraction of its size
};

struct CameraMatrices {
  Mat4 view{}, projection{}, viewProjection{};
  Vec3f eye{};            // perspective: eye position; ortho: a point behind the front
  Vec3f forward{};        // unit viewing direction
  bool orthographic = true;
};

// Frames the lab region [lo, hi] (DrawList::boundsLo/Hi) in a viewport of the given aspect (w/h).
CameraMatrices cameraMatrices(const Camera& camera, const Vec3f& lo, const Vec3f& hi, float aspect);

// Pixel coordinates (x right, y down, 0..width / 0..height) of a lab point.
std::array<float, 2> projectToPixel(const CameraMatrices& m, const Vec3f& point, int width, int height);

Mat4 multiply(const Mat4& a, const Mat4& b);

}  // namespace vibrobed::render
