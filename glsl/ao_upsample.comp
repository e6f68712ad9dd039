#version 450
// ao_upsample.comp — the half-size AO back to full size at --ao-scale 1/2.
//
// Input:  u_gbuffer (the half-size G-buffer, ao_downsample.comp's), u_gbuffer_full (the frame's),
//         the half-size AO: u_ao (blurred) with UPSAMPLE_READS_BLURRED, else u_ao_raw.
// Output: u_ao_upsampled, the full-size AO the shading and every metric read.
// The push block is the full-size image's (size, principal point, 1/f); the half-size image's
// are derived: ⌈size/2⌉, principal / 2, 2 / f (exact in binary floating point).
//
// Full-size pixel p's centre lies at u = (p + 1/2)/2 − 1/2 in half-size pixels, between the four
// texels b + (i, j), b = ⌊u⌋ = ⌊(p − 1)/2⌋, with bilinear weights from the fraction f = u − b,
// 3/4 for even p and 1/4 for odd (each axis):
//     β_ij = (i ? f.x : 1 − f.x) (j ? f.y : 1 − f.y),    texels clamped to the image.
// UPSAMPLE_JOINT (joint bilateral [Kopf et al. 2007], as depth-aware upsamplers weigh): each
// texel's surface Q against the full-size pixel's P by the blur's geometric weight,
//     AO(p) = Σ β_ij w(P, Q_ij) AO_half(b + (i, j)) / Σ β_ij w(P, Q_ij),
//     w = max(0, 1 − (|(Q − P)·n_p| / (σ R))²) · max(0, n_p·n_q)^8      (ao_common.glsl),
// so a pixel on one side of a silhouette reads that side's texels only; where all four weigh
// nothing (a feature thinner than the half-size grid), the texel of the nearest depth alone
// (nearest-depth upsampling), and 1 where all four are background.
// Without UPSAMPLE_JOINT: Σ β_ij AO_half(b + (i, j)), the plain bilinear control.
// Background pixels are 1.
#include "ao_common.glsl"

layout(set = 0, binding = BINDING_GBUFFER_FULL, rgba32f) uniform readonly image2D u_gbuffer_full;
layout(set = 0, binding = BINDING_AO_RAW, r32f) uniform readonly image2D u_ao_raw;
layout(set = 0, binding = BINDING_AO, r32f) uniform readonly image2D u_ao;
layout(set = 0, binding = BINDING_AO_UPSAMPLED, r32f) uniform writeonly image2D u_ao_upsampled;

const bool JOINT = (KERNEL_MODE & UPSAMPLE_JOINT) != 0;
const bool READS_BLURRED = (KERNEL_MODE & UPSAMPLE_READS_BLURRED) != 0;

// The half-size G-buffer's surface at texel q: its depth on the half-size pixel's view ray.
Surface fetch_half(ivec2 q) {
    vec4 g = imageLoad(u_gbuffer, q);
    vec2 c = (vec2(q) + 0.5 - pc.principal * 0.5) * (pc.inv_focal * 2.0);
    Surface s;
    s.depth = g.w;
    s.normal = g.xyz;
    s.pos = g.w * vec3(c.x, -c.y, -1.0);
    return s;
}

float half_ao(ivec2 q) { return READS_BLURRED ? imageLoad(u_ao, q).x : imageLoad(u_ao_raw, q).x; }

void main() {
    load_params();
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (!in_image(p)) return;
    vec4 g = imageLoad(u_gbuffer_full, p);
    Surface c;
    c.depth = g.w;
    c.normal = g.xyz;
    c.pos = g.w * view_ray(p);
    if (is_background(c)) {
        imageStore(u_ao_upsampled, p, vec4(1.0));
        return;
    }
    ivec2 half_size = (pc.size + 1) >> 1;
    ivec2 b = (p - 1) >> 1;   // arithmetic shift: ⌊(p − 1)/2⌋, −1 at p = 0
    vec2 f = mix(vec2(0.75), vec2(0.25), vec2(p & 1));
    float sum = 0.0;
    float weight = 0.0;
    float nearest_ao = 1.0;
    float nearest_dz = 3.0e38;   // above every finite depth difference
    for (int j = 0; j < 2; ++j) {
        for (int i = 0; i < 2; ++i) {
            ivec2 q = clamp(b + ivec2(i, j), ivec2(0), half_size - 1);
            float beta = (i == 1 ? f.x : 1.0 - f.x) * (j == 1 ? f.y : 1.0 - f.y);
            float ao = half_ao(q);
            if (JOINT) {
                Surface s = fetch_half(q);
                beta *= geometric_weight(c, s);
                float dz = abs(s.depth - c.depth);
                if (!is_background(s) && dz < nearest_dz) {
                    nearest_dz = dz;
                    nearest_ao = ao;
                }
            }
            sum += beta * ao;
            weight += beta;
        }
    }
    imageStore(u_ao_upsampled, p, vec4(weight > 0.0 ? sum / weight : nearest_ao));
}
