#version 330 core
// Ray-cast sphere impostor with exact depth and Lambert + Blinn-Phong lighting in view space.
// Kept cheap for llvmpipe: writing gl_FragDepth runs this for every covered fragment.
in vec3 v_position;
in vec3 v_center;
in float v_radius;
in vec3 v_color;
uniform mat4 u_projection;
uniform int u_orthographic;
uniform vec3 u_lightDirection;  // view space, unit, towards the light
uniform vec3 u_halfway;         // Blinn half vector for a viewer along +z (view space)
out vec4 o_color;
void main() {
  vec3 origin = u_orthographic == 1 ? vec3(v_position.xy, 0.0) : vec3(0.0);
  vec3 direction = u_orthographic == 1 ? vec3(0.0, 0.0, -1.0) : normalize(v_position);
  vec3 oc = origin - v_center;
  float b = dot(oc, direction);
  float h = b * b - (dot(oc, oc) - v_radius * v_radius);
  if (h < 0.0) discard;
  vec3 hit = origin + (-b - sqrt(h)) * direction;
  vec3 normal = (hit - v_center) / v_radius;
  float zc = u_projection[2][2] * hit.z + u_projection[3][2];
  float wc = u_projection[2][3] * hit.z + u_projection[3][3];
  gl_FragDepth = 0.5 * zc / wc + 0.5;
  float diffuse = max(dot(normal, u_lightDirection), 0.0);
  float s = max(dot(normal, u_halfway), 0.0);  // s^32 by squaring
  s *= s; s *= s; s *= s; s *= s; s *= s;
  o_color = vec4(v_color * (0.35 + 0.65 * diffuse) + 0.25 * s, 1.0);
}
