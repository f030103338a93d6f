#version 330 core
// Ray-cast sphere impostor with exact depth and Lambert + Blinn-Phong lighting in view space.
// Kept cheap for llvmpipe: writing gl_FragDepth runs this for every covered fragment.
in vec2 v_local;
flat in vec3 v_center;
flat in float v_radius;
flat in float v_grow;
flat in vec3 v_color;
uniform mat4 u_projection;
uniform int u_orthographic;
uniform int u_points;
uniform vec3 u_lightDirection;  // view space, unit, towards the light
uniform vec3 u_halfway;         // Blinn half vector for a viewer along +z (view space)
out vec4 o_color;
void main() {
  vec2 local = u_points == 1 ? (gl_PointCoord * 2.0 - 1.0) * vec2(v_grow, -v_grow) : v_local;
  vec3 normal;
  float z;  // view space depth of the hit
  if (u_orthographic == 1) {  // parallel rays along -z: the hit is straight above the disc point
    float d2 = dot(local, local);
    if (d2 > 1.0) discard;
    normal = vec3(local, sqrt(1.0 - d2));
    z = v_center.z + v_radius * normal.z;
  } else {  // a ray from the eye through the quad point
    vec3 direction = normalize(v_center + vec3(local * v_radius, v_radius));
    float b = dot(-v_center, direction);
    float h = b * b - (dot(v_center, v_center) - v_radius * v_radius);
    if (h < 0.0) discard;
    vec3 hit = (-b - sqrt(h)) * direction;
    normal = (hit - v_center) / v_radius;
    z = hit.z;
  }
  float zc = u_projection[2][2] * z + u_projection[3][2];
  float wc = u_projection[2][3] * z + u_projection[3][3];
  gl_FragDepth = 0.5 * zc / wc + 0.5;
  float diffuse = max(dot(normal, u_lightDirection), 0.0);
  float s = max(dot(normal, u_halfway), 0.0);  // s^32 by squaring
  s *= s; s *= s; s *= s; s *= s; s *= s;
  o_color = vec4(v_color * (0.35 + 0.65 * diffuse) + 0.25 * s, 1.0);
}
