#version 330 core
// Instanced arrows: a flat arrow shape along the gas velocity, turned to face the camera.
layout(location = 0) in vec2 a_shape;   // x along the arrow [0, 1], y across (in arrow widths)
layout(location = 1) in vec3 a_base;    // lab frame [m]
layout(location = 2) in vec3 a_vector;  // scaled velocity [m]
layout(location = 3) in vec3 a_color;
uniform mat4 u_viewProjection;
uniform vec3 u_forward;  // viewing direction
uniform float u_width;   // arrow half-width [m]
out vec3 v_color;
void main() {
  float len = length(a_vector);
  vec3 along = len > 0.0 ? a_vector / len : vec3(0.0, 0.0, 1.0);
  vec3 side = cross(along, u_forward);
  side = length(side) > 1e-6 ? normalize(side) : vec3(1.0, 0.0, 0.0);
  float width = min(u_width, 0.3 * len);
  vec3 p = a_base + along * (a_shape.x * len) + side * (a_shape.y * width);
  v_color = a_color;
  gl_Position = u_viewProjection * vec4(p, 1.0);
}
