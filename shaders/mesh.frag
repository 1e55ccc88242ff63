#version 330 core
// Surface: two-light Blinn-Phong (key and fill) on each part's material, or on a heat-map colour
// where the part shows the heat map (skin and lips).
// Lines and points: a flat colour.
in vec3 view_normal;
in vec3 view_position;
in float heat;
in vec4 material;   // rgb albedo, w heat-map weight
in vec2 highlight;  // specular strength, exponent

uniform int mode;           // 0 shaded surface, 1 heat map, 2 flat colour
uniform vec3 flat_colour;
uniform float heat_max;     // heat value shown as the top of the colour scale
uniform float opacity;      // below 1 over a photo, so the photo shows through
uniform int photo_colours;  // 1: the albedo is a photo's, already lit: soft shading, no gamma

out vec4 fragment;

// The "turbo" colour map's polynomials (red, green, blue; six coefficients each, constant first),
// uploaded by the renderer from the one table, viewer/state/heat_colours.hpp.
uniform float heat_polynomials[18];

vec3 heat_colour(float t) {
    t = clamp(t, 0.0, 1.0);
    vec3 c = vec3(0.0);
    for (int i = 5; i >= 0; --i) c = c * t + vec3(heat_polynomials[i], heat_polynomials[6 + i], heat_polynomials[12 + i]);
    return clamp(c, 0.0, 1.0);
}

void main() {
    if (mode == 2) {
        fragment = vec4(flat_colour, opacity);
        return;
    }
    vec3 n = normalize(view_normal);
    if (!gl_FrontFacing) n = -n;  // the inside of the open mouth and the mask's back
    vec3 eye = normalize(-view_position);
    vec3 key = normalize(vec3(0.45, 0.55, 0.70));
    vec3 fill = normalize(vec3(-0.60, -0.10, 0.55));
    vec3 albedo = material.rgb;
    if (mode == 1) albedo = mix(albedo, heat_colour(heat / max(heat_max, 1e-6)), material.w);
    float diffuse = 0.80 * max(dot(n, key), 0.0) + 0.30 * max(dot(n, fill), 0.0);
    float specular = highlight.x * pow(max(dot(n, normalize(key + eye)), 0.0), highlight.y);
    if (photo_colours == 1) {
        fragment = vec4(albedo * (0.62 + 0.45 * diffuse) + vec3(specular), opacity);
        return;
    }
    vec3 colour = albedo * (0.16 + diffuse) + vec3(specular);
    fragment = vec4(pow(colour, vec3(1.0 / 1.15)), opacity);
}
