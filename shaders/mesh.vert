#version 330 core
// One vertex shader for the surface, its wireframe and the landmark points.
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in float scalar;  // heat-map value (mm from the person's apathy shape)
layout(location = 3) in vec4 albedo_heat;  // the part's colour; w = 1 where the heat map shows (skin, lips)
layout(location = 4) in vec2 shine;        // the part's highlight strength and exponent

uniform mat4 model_view;
uniform mat4 projection;
uniform float point_size;
uniform float depth_bias;  // pulls lines and points towards the eye so they win the depth test

out vec3 view_normal;
out vec3 view_position;
out float heat;
out vec4 material;
out vec2 highlight;

void main() {
    vec4 p = model_view * vec4(position, 1.0);
    view_position = p.xyz;
    view_normal = mat3(model_view) * normal;  // the camera's model-view has no scaling
    heat = scalar;
    material = albedo_heat;
    highlight = shine;
    gl_Position = projection * p;
    gl_Position.z -= depth_bias * gl_Position.w;
    gl_PointSize = point_size;
}
