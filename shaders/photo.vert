#version 330 core
// The photo behind a fitted mesh: one quad over the viewport, made from gl_VertexID (no buffers).
out vec2 uv;

void main() {
    vec2 corner = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1));
    uv = vec2(corner.x, 1.0 - corner.y);  // the image's rows run top-down
    gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
