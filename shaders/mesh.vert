#version 330 core
// One vertex shader for the surface, its wireframe and the landmark points.
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in float scalar;  // heat-map value (mm from the person's apathy shape)

uniform mat4 model_view;
uniform mat4 projection;
uniform float point_size;
uniform float depth_bias;  // pulls lines and points towards the eye so they win the depth test

out vec3 view_normal;
out vec3 view_position;
out float heat;

void main() {
    vec4 p = model_view * vec4(position, 1.0);
    view_position = p.xyz;
    view_normal = mat3(model_view) * normal;  // the camera's model-view has no scaling
    heat = scalar;
    gl_Position = projection * p;
    gl_Position.z -= depth_bias * gl_Position.w;
    gl_PointSize = point_size;
}
