#version 330 core
in vec2 uv;
uniform sampler2D photo;
out vec4 fragment;

void main() { fragment = vec4(texture(photo, uv).rgb, 1.0); }
