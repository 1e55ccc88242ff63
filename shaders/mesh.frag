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

// A compact approximation of the "turbo" colour map (Mikhailov 2019), t in [0, 1].
vec3 heat_colour(float t) {
    t = clamp(t, 0.0, 1.0);
    const vec4 kr = vec4(0.13572138, 4.61539260, -42.66032258, 132.13108234);
    const vec4 kg = vec4(0.09140261, 2.19418839, 4.84296658, -14.18503333);
    const vec4 kb = vec4(0.10667330, 12.64194608, -60.58204836, 110.36276771);
    const vec2 kr2 = vec2(-152.94239396, 59.28637943);
    const vec2 kg2 = vec2(4.27729857, 2.82956604);
    const vec2 kb2 = vec2(-89.90310912, 27.34824973);
    vec4 v4 = vec4(1.0, t, t * t, t * t * t);
    vec2 v2 = v4.zw * v4.z;
    return vec3(dot(v4, kr) + dot(v2, kr2), dot(v4, kg) + dot(v2, kg2), dot(v4, kb) + dot(v2, kb2));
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
