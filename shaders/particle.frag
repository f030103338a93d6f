#version 330 core
// Ray-cast sphere impostor with exact depth and Lambert + Blinn-Phong lighting in view space.
in vec3 v_position;
in vec3 v_center;
in float v_radius;
in vec3 v_color;
uniform mat4 u_projection;
uniform int u_orthographic;
uniform vec3 u_lightDirection;  // view space, unit, towards the light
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
  vec4 clip = u_projection * vec4(hit, 1.0);
  gl_FragDepth = 0.5 * clip.z / clip.w + 0.5;
  float diffuse = max(dot(normal, u_lightDirection), 0.0);
  vec3 halfway = normalize(u_lightDirection - direction);
  float specular = pow(max(dot(normal, halfway), 0.0), 32.0);
  o_color = vec4(v_color * (0.35 + 0.65 * diffuse) + 0.25 * specular, 1.0);
}
