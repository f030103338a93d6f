// Front (orthographic) and orbit (perspective) cameras framing the region the box sweeps.
#include "render/camera.h"

#include <algorithm>
#include <cmath>

namespace vibrobed::render {

namespace {

Vec3f sub(const Vec3f& a, const Vec3f& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
float dot3(const Vec3f& a, const Vec3f& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3f cross3(const Vec3f& a, const Vec3f& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3f normalize(const Vec3f& a) {
  const float l = std::sqrt(dot3(a, a));
  return {a[0] / l, a[1] / l, a[2] / l};
}

Mat4 lookAt(const Vec3f& eye, const Vec3f& forward, const Vec3f& up) {
  const Vec3f f = normalize(forward), s = normalize(cross3(f, up)), u = cross3(s, f);
  return {s[0], u[0], -f[0], 0, s[1], u[1], -f[1], 0, s[2], u[2], -f[2], 0,
          -dot3(s, eye), -dot3(u, eye), dot3(f, eye), 1};
}

Mat4 ortho(float l, float r, float b, float t, float n, float f) {
  return {2 / (r - l), 0, 0, 0, 0, 2 / (t - b), 0, 0, 0, 0, -2 / (f - n), 0,
          -(r + l) / (r - l), -(t + b) / (t - b), -(f + n) / (f - n), 1};
}

Mat4 perspective(float fovY, float aspect, float n, float f) {
  const float c = 1 / std::tan(fovY / 2);
  return {c / aspect, 0, 0, 0, 0, c, 0, 0, 0, 0, (f + n) / (n - f), -1, 0, 0, 2 * f * n / (n - f), 0};
}

}  // namespace

Mat4 multiply(const Mat4& a, const Mat4& b) {
  Mat4 r{};
  for (int c = 0; c < 4; ++c)
    for (int row = 0; row < 4; ++row) {
      float s = 0;
      for (int k = 0; k < 4; ++k) s += a[k * 4 + row] * b[c * 4 + k];
      r[c * 4 + row] = s;
    }
  return r;
}

CameraMatrices cameraMatrices(const Camera& camera, const Vec3f& lo, const Vec3f& hi, float aspect) {
  CameraMatrices m;
  const Vec3f centre{(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
  const Vec3f size = sub(hi, lo);
  const float radius = 0.5f * std::sqrt(dot3(size, size));
  if (camera.mode == CameraMode::Front) {
    // x right, z up; fit width and height with the margin, keep the aspect
    float halfW = 0.5f * size[0] * (1 + 2 * camera.margin), halfH = 0.5f * size[2] * (1 + 2 * camera.margin);
    if (halfW / halfH > aspect) halfH = halfW / aspect;
    else halfW = halfH * aspect;
    halfW /= camera.zoom;
    halfH /= camera.zoom;
    m.forward = {0, 1, 0};
    m.eye = {centre[0], lo[1] - 2 * radius - 1e-6f, centre[2]};
    m.view = lookAt(m.eye, m.forward, {0, 0, 1});
    m.projection = ortho(-halfW, halfW, -halfH, halfH, radius * 0.5f, radius * 5 + 1e-6f);
    m.orthographic = true;
  } else {
    const float distance = radius / std::sin(camera.fovY / 2) / camera.zoom;
    const float cp = std::cos(camera.pitch), sp = std::sin(camera.pitch);
    m.forward = normalize({std::sin(camera.yaw) * cp, std::cos(camera.yaw) * cp, -sp});
    m.eye = {centre[0] - distance * m.forward[0], centre[1] - distance * m.forward[1],
             centre[2] - distance * m.forward[2]};
    m.view = lookAt(m.eye, m.forward, {0, 0, 1});
    m.projection = perspective(camera.fovY, aspect, std::max(distance - 2 * radius, distance * 0.01f),
                               distance + 2 * radius);
    m.orthographic = false;
  }
  m.viewProjection = multiply(m.projection, m.view);
  return m;
}

std::array<float, 2> projectToPixel(const CameraMatrices& m, const Vec3f& p, int width, int height) {
  const Mat4& a = m.viewProjection;
  float clip[4];
  for (int row = 0; row < 4; ++row) clip[row] = a[row] * p[0] + a[4 + row] * p[1] + a[8 + row] * p[2] + a[12 + row];
  const float x = clip[0] / clip[3], y = clip[1] / clip[3];
  return {(x * 0.5f + 0.5f) * width, (0.5f - y * 0.5f) * height};
}

}  // namespace vibrobed::render
