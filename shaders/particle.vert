#version 330 core
// Sphere impostor, ray-cast in particle.frag: a point sprite per particle (orthographic view,
// the fast path on llvmpipe) or a camera-facing instanced quad (perspective, or huge particles).
// Per-instance values are flat varyings; only the quad coordinate is interpolated.
layout(location = 0) in vec2 a_corner;   // quad corner in [-1, 1]^2 (quads only)
layout(location = 1) in vec3 a_center;   // lab frame [m]
layout(location = 2) in float a_radius;  // [m]
layout(location = 3) in vec3 a_color;    // sRGB
uniform mat4 u_view;
uniform mat4 u_projection;
uniform int u_orthographic;
uniform int u_points;        // 1: GL_POINTS, the quad coordinate comes from gl_PointCoord
uniform float u_pixelScale;  // pixels per metre at w = 1: P[1][1] * viewport height / 2
out vec2 v_local;          // position on the quad in radii (|v_local| <= 1 inside the disc in ortho)
flat out vec3 v_center;    // view space sphere centre
flat out float v_radius;
flat out float v_grow;     // quad half-size / radius
flat out vec3 v_color;
void main() {
  vec4 c = u_view * vec4(a_center, 1.0);
  float grow = 1.0;
  if (u_orthographic == 0) {  // the silhouette of a near sphere is wider than its radius
    float d = length(c.xyz);
    grow = d / sqrt(max(d * d - a_radius * a_radius, 1e-30)) * 1.02;
  }
  v_center = c.xyz;
  v_radius = a_radius;
  v_grow = grow;
  v_color = a_color;
  vec2 corner = u_points == 1 ? vec2(0.0) : a_corner;
  v_local = corner * grow;
  gl_Position = u_projection * vec4(c.xyz + vec3(v_local * a_radius, a_radius), 1.0);
  gl_PointSize = 2.0 * a_radius * grow * u_pixelScale / gl_Position.w;
}
