#version 330 core
// Sphere impostor: a camera-facing quad per particle instance, ray-cast in particle.frag.
layout(location = 0) in vec2 a_corner;   // quad corner in [-1, 1]^2
layout(location = 1) in vec3 a_center;   // lab frame [m]
layout(location = 2) in float a_radius;  // [m]
layout(location = 3) in vec3 a_color;    // sRGB
uniform mat4 u_view;
uniform mat4 u_projection;
uniform int u_orthographic;
out vec3 v_position;  // view space point on the quad
out vec3 v_center;    // view space sphere centre
out float v_radius;
out vec3 v_color;
void main() {
  vec4 c = u_view * vec4(a_center, 1.0);
  float grow = 1.0;
  if (u_orthographic == 0) {  // the silhouette of a near sphere is wider than its radius
    float d = length(c.xyz);
    grow = d / sqrt(max(d * d - a_radius * a_radius, 1e-30)) * 1.02;
  }
  v_center = c.xyz;
  v_radius = a_radius;
  v_color = a_color;
  v_position = c.xyz + vec3(a_corner * a_radius * grow, a_radius);
  gl_Position = u_projection * vec4(v_position, 1.0);
}
