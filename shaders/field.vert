#version 330 core
// A textured rectangle: the colormapped field underlay (lab frame) or the legend bar (screen).
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec2 a_uv;
uniform mat4 u_viewProjection;
out vec2 v_uv;
void main() {
  v_uv = a_uv;
  gl_Position = u_viewProjection * vec4(a_position, 1.0);
}
