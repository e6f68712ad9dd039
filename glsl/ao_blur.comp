#version 450
// ao_blur.comp — the blurs over the interleaved pattern's support: geometry-aware
// (cross-bilateral) over the whole window, the same as two 1-D passes, or a box.
//
// Input:  u_gbuffer, u_ao_raw (any variant's unblurred AO); BLUR_Y reads u_ao_blur_x.
// Output: u_ao = blurred AO (BLUR_X writes u_ao_blur_x).
// The window is (2r + 1)² pixels with r = floor(m / 2). For even m its outermost rows and
// columns weigh 1/2: offsets -r and +r fall on the same pattern cell, so every one of the m²
// frame directions gets the same total weight and the result is not shifted by half a pixel.
// With b the box weights and w = geometric_weight (plane distance and normal similarity):
// mode BLUR_BILATERAL: (2r + 1)² taps,
//     AO(p) = Σ_q b(q - p) w(p, q) AO_raw(q) / Σ_q b(q - p) w(p, q)
// modes BLUR_X then BLUR_Y (separable, as HBAO+ runs its blur): 2 (2r + 1) taps,
//     AO_x(p) = Σ_dx b(dx) w(p, p + (dx, 0)) AO_raw(p + (dx, 0)) / Σ_dx b(dx) w(p, p + (dx, 0))
//     AO(p)   = Σ_dy b(dy) w(p, p + (0, dy)) AO_x(p + (0, dy))   / Σ_dy b(dy) w(p, p + (0, dy))
//     (the bilateral window's weight w(p, q) factored as if it were w(p, q_x) w(p, q_y): the
//     same on a plane, not across a crease)
// mode BLUR_BOX: (2r + 1)² taps, no geometric weight (the box matched to the pattern, as
//     Crytek's 4×4 blur), background excluded (c(q) = 1 where q holds geometry, else 0):
//     AO(p) = Σ_q b(q - p) c(q) AO_raw(q) / Σ_q b(q - p) c(q)
// Background pixels stay 1 and are never averaged in (their weight is 0).
// With KERNEL_BENT the bent normal (bent.glsl) is filtered with the same weights and normalised
// again: u_bent_raw → u_bent (BLUR_X: → u_bent_blur_x, BLUR_Y: u_bent_blur_x → u_bent),
//     B(p) = normalize(Σ_q b(q - p) w(p, q) B_raw(q))
// (the weights' sum cancels in the normalisation). Background stores 0.
#include "ao_common.glsl"

layout(set = 0, binding = BINDING_AO_RAW, r32f) uniform readonly image2D u_ao_raw;
layout(set = 0, binding = BINDING_AO, r32f) uniform writeonly image2D u_ao;
layout(set = 0, binding = BINDING_AO_BLUR_X, r32f) uniform image2D u_ao_blur_x;
layout(set = 0, binding = BINDING_BENT_RAW, rgba16f) uniform readonly image2D u_bent_raw;
layout(set = 0, binding = BINDING_BENT, rgba16f) uniform writeonly image2D u_bent;
layout(set = 0, binding = BINDING_BENT_BLUR_X, rgba16f) uniform image2D u_bent_blur_x;

void store_bent(ivec2 p, vec4 value) {
    if (KERNEL_BENT == 0) return;
    if (KERNEL_MODE == BLUR_X) imageStore(u_bent_blur_x, p, value);
    else imageStore(u_bent, p, value);
}

// BLUR_*: the modes, from build.rs's MODES table (ao_layout.glsl).

float box_weight(int o, int r, bool even) { return (even && abs(o) == r && r > 0) ? 0.5 : 1.0; }

void main() {
    load_params();
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (!in_image(p)) return;
    Surface c = fetch_surface(p);
    if (is_background(c)) {
        if (KERNEL_MODE == BLUR_X) imageStore(u_ao_blur_x, p, vec4(1.0));
        else imageStore(u_ao, p, vec4(1.0));
        store_bent(p, vec4(0.0));
        return;
    }
    const int r = KERNEL_PATTERN / 2;
    const bool even = (KERNEL_PATTERN % 2) == 0;
    float sum = 0.0;
    float weight = 0.0;
    vec3 bent = vec3(0.0);
    if (KERNEL_MODE == BLUR_X || KERNEL_MODE == BLUR_Y) {
        const ivec2 axis = KERNEL_MODE == BLUR_X ? ivec2(1, 0) : ivec2(0, 1);
        for (int o = -r; o <= r; ++o) {
            ivec2 q = p + o * axis;
            if (!in_image(q)) continue;
            float w = box_weight(o, r, even) * geometric_weight(c, fetch_surface(q));
            float ao = KERNEL_MODE == BLUR_X ? imageLoad(u_ao_raw, q).x : imageLoad(u_ao_blur_x, q).x;
            sum += w * ao;
            weight += w;
            if (KERNEL_BENT != 0) bent += w * (KERNEL_MODE == BLUR_X ? imageLoad(u_bent_raw, q).xyz : imageLoad(u_bent_blur_x, q).xyz);
        }
    } else {
        for (int dy = -r; dy <= r; ++dy) {
            for (int dx = -r; dx <= r; ++dx) {
                ivec2 q = p + ivec2(dx, dy);
                if (!in_image(q)) continue;
                float g = KERNEL_MODE == BLUR_BOX ? (imageLoad(u_gbuffer, q).w > 0.0 ? 1.0 : 0.0) : geometric_weight(c, fetch_surface(q));
                float w = box_weight(dx, r, even) * box_weight(dy, r, even) * g;
                sum += w * imageLoad(u_ao_raw, q).x;
                weight += w;
                if (KERNEL_BENT != 0) bent += w * imageLoad(u_bent_raw, q).xyz;
            }
        }
    }
    // weight ≥ 1: the centre always counts
    if (KERNEL_MODE == BLUR_X) imageStore(u_ao_blur_x, p, vec4(sum / weight));
    else imageStore(u_ao, p, vec4(sum / weight));
    // the centre's own B_raw is a unit vector with weight ≥ 1, but neighbours can cancel it
    float len = length(bent);
    store_bent(p, vec4(len > 1e-20 ? bent / len : c.normal, 0.0));
}
