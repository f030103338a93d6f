#version 330 core
in vec2 v_uv;
uniform sampler2D u_texture;
uniform float u_opacity;
out vec4 o_color;
void main() { o_color = vec4(texture(u_texture, v_uv).rgb, u_opacity); }
