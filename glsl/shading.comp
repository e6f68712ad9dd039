#version 450
// shading.comp — the final shading of the paper's Fig. 4 (last row): direct light from the
// scene's lights, ambient light scaled by the AO, tone mapping, sRGB encoding.
//
// Built in six forms by build.rs: with or without HAS_AO (an AO image to scale the ambient
// term by), with or without HAS_SHADOWS (shadow maps for the lights that ask for them), and with
// AO, with or without HAS_BENT (the AO passes' bent normal, the `bent` effect), so a frame
// binds, and allocates, only what its scene calls for.
//
// Inputs: u_gbuffer (normal, linear depth; view space), u_albedo (diffuse albedo), u_ao (AO,
// 1 = open), u_shadow[i] (depth maps, compared with a sampler), u_lights (the lights, in view
// space). Output: u_final, rgba8 (sRGB-encoded, tone-mapped). Background pixels get the sky
// colour.
//
// Per pixel, with v the unit vector to the eye, and for each light i its unit direction l_i,
// its irradiance E_i (colour × intensity, divided by d² for a point light), its shadow-map
// visibility vis_i (1 without shadows) and the half vector h_i = normalize(l_i + v):
//     L = albedo · E_amb · G(AO^power) + Σ_i vis_i · E_i · max(0, n·l_i) · (albedo + k_s (n·h_i)^s)
// (Lambert plus Blinn-Phong with shininess s; AO = 1 without AO), then Reinhard tone mapping
// per channel, L / (1 + L), and the sRGB transfer function. The ambient term, by the push
// constant's mode bits (build.rs's SHADING_* modes; the CPU twin is src/cpu/shading.rs):
//   E_amb = ambient, the constant of the paper's Fig. 4 (no bit), or with SHADING_SKY_GRADIENT
//     the irradiance of a sky whose radiance rises linearly with height, L(ω) = ambient ·
//     (1 + g ω·up) (g = up.w): for a surface facing d, E(d) = ambient · (1 + (2/3) g d·up)
//     (the cosine-weighted mean of a linear function over the hemisphere around d), looked up
//     along the bent normal with SHADING_ALONG_BENT, else along n;
//   G(V) = V, or with SHADING_MULTIBOUNCE the multi-bounce fit of [JWPJ16] (its cubic fit of
//     the light the occluders bounce back, per channel with the albedo ρ):
//     G(V) = max(V, ((a V + b) V + c) V),
//     a = 2.0404 ρ - 0.3324, b = -4.7951 ρ + 0.6417, c = 2.7552 ρ + 0.6903,
//     which lifts V = 0.3 to 0.71 at ρ = 1 and leaves V where ρ = 0 (the cubic stays below V).
// Workgroup: specialisation constants SPEC_WORKGROUP_X/Y, the AO kernels' choice
// (src/gpu/ao_passes.rs, workgroup_size); 16 × 16 unless set.
layout(local_size_x = 16, local_size_y = 16, local_size_z = 1) in;
#include "ao_layout.glsl"
layout(local_size_x_id = SPEC_WORKGROUP_X, local_size_y_id = SPEC_WORKGROUP_Y) in;   // as the AO kernels'

// MAX_LIGHTS and MAX_SHADOW_MAPS: build.rs's SHADING_LIMITS (ao_layout.glsl).

struct Light {
    vec4 position_or_direction;  // xyz: view-space position (point) or direction *to* the light (directional); w: 1 point, 0 directional
    vec4 radiance;               // rgb: colour × intensity; w: shadow map index, or -1
    mat4 shadow_view_proj;       // view space → the light's clip space
};

layout(set = 0, binding = SHADING_BINDING_GBUFFER, rgba32f) uniform readonly image2D u_gbuffer;
layout(set = 0, binding = SHADING_BINDING_ALBEDO, rgba8) uniform readonly image2D u_albedo;
layout(set = 0, binding = SHADING_BINDING_FINAL, rgba8) uniform writeonly image2D u_final;
layout(set = 0, binding = SHADING_BINDING_LIGHTS, std140) uniform Lights {
    vec4 ambient;        // rgb: ambient radiance
    vec4 sky;            // rgb: background colour
    vec4 specular;       // rgb: k_s; w: shininess
    ivec4 counts;        // x: number of lights
    vec4 up;             // xyz: the world's up in view space; w: the sky gradient g
    Light lights[MAX_LIGHTS];
} u_lights;
#ifdef HAS_AO
layout(set = 0, binding = SHADING_BINDING_AO, r32f) uniform readonly image2D u_ao;
#endif
#ifdef HAS_BENT
layout(set = 0, binding = SHADING_BINDING_BENT, rgba16f) uniform readonly image2D u_bent;
#endif
#ifdef HAS_SHADOWS
layout(set = 0, binding = SHADING_BINDING_SHADOW_MAPS) uniform sampler2DShadow u_shadow[MAX_SHADOW_MAPS];
#endif

layout(push_constant) uniform ShadingPush {
    ivec2 size;
    vec2 principal;
    float inv_focal;
    float shadow_bias;   // in the light's normalised depth
    float ao_power;      // the AO's strength: ambient × AO^power (1 = the AO as estimated)
    int   mode;          // SHADING_* bits: the ambient term's lookup and the multi-bounce fit
} pc;

// E_amb: the constant ambient, or the sky gradient's irradiance facing d
vec3 ambient_irradiance(vec3 d) {
    vec3 ambient = u_lights.ambient.rgb;
    if ((pc.mode & SHADING_SKY_GRADIENT) == 0) return ambient;
    return ambient * (1.0 + (2.0 / 3.0) * u_lights.up.w * dot(d, u_lights.up.xyz));
}

// G(V): the AO, or the multi-bounce fit with the albedo
vec3 ambient_visibility(float v, vec3 albedo) {
    if ((pc.mode & SHADING_MULTIBOUNCE) == 0) return vec3(v);
    vec3 a = 2.0404 * albedo - 0.3324;
    vec3 b = -4.7951 * albedo + 0.6417;
    vec3 c = 2.7552 * albedo + 0.6903;
    return max(vec3(v), ((a * v + b) * v + c) * v);
}

vec3 srgb_encode(vec3 linear) {
    vec3 lo = linear * 12.92;
    vec3 hi = 1.055 * pow(linear, vec3(1.0 / 2.4)) - 0.055;
    return mix(hi, lo, lessThanEqual(linear, vec3(0.0031308)));
}

float visibility(Light light, vec3 pos, vec3 n) {
#ifdef HAS_SHADOWS
    int map = int(light.radiance.w);
    if (map < 0) return 1.0;
    vec4 clip = light.shadow_view_proj * vec4(pos, 1.0);
    vec3 ndc = clip.xyz / clip.w;
    vec2 uv = ndc.xy * 0.5 + 0.5;
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0))) || ndc.z > 1.0) return 1.0;
    // Constant indices only: dynamic indexing of a sampler array needs a device feature.
    vec3 coord = vec3(uv, ndc.z - pc.shadow_bias);
    switch (map) {
        case 0: return texture(u_shadow[0], coord);
        case 1: return texture(u_shadow[1], coord);
        case 2: return texture(u_shadow[2], coord);
        default: return texture(u_shadow[3], coord);
    }
#else
    return 1.0;
#endif
}

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(p, pc.size))) return;
    vec4 g = imageLoad(u_gbuffer, p);
    if (!(g.w > 0.0)) {
        imageStore(u_final, p, vec4(srgb_encode(u_lights.sky.rgb), 1.0));
        return;
    }
    vec2 c = (vec2(p) + 0.5 - pc.principal) * pc.inv_focal;
    vec3 pos = g.w * vec3(c.x, -c.y, -1.0);
    vec3 n = g.xyz;
    vec3 v = normalize(-pos);
    vec3 albedo = imageLoad(u_albedo, p).rgb;
    float ao = 1.0;
#ifdef HAS_AO
    ao = pow(max(imageLoad(u_ao, p).x, 0.0), pc.ao_power);
#endif
    vec3 lookup = n;
#ifdef HAS_BENT
    if ((pc.mode & SHADING_ALONG_BENT) != 0) lookup = imageLoad(u_bent, p).xyz;
#endif
    vec3 radiance = albedo * ambient_irradiance(lookup) * ambient_visibility(ao, albedo);
    for (int i = 0; i < u_lights.counts.x; ++i) {
        Light light = u_lights.lights[i];
        vec3 l;
        vec3 e = light.radiance.rgb;
        if (light.position_or_direction.w > 0.5) {
            vec3 to_light = light.position_or_direction.xyz - pos;
            float d2 = max(dot(to_light, to_light), 1e-8);
            l = to_light * inversesqrt(d2);
            e /= d2;
        } else {
            l = normalize(light.position_or_direction.xyz);
        }
        float n_dot_l = max(0.0, dot(n, l));
        if (n_dot_l <= 0.0) continue;
        vec3 h = normalize(l + v);
        float spec = pow(max(0.0, dot(n, h)), u_lights.specular.w);
        radiance += visibility(light, pos, n) * e * n_dot_l * (albedo + u_lights.specular.rgb * spec);
    }
    vec3 mapped = radiance / (1.0 + radiance);
    imageStore(u_final, p, vec4(srgb_encode(mapped), 1.0));
}
