#version 450
// ao_blur.comp — geometry-aware (cross-bilateral) blur over the interleaved pattern's support.
//
// Input:  u_gbuffer, u_ao_raw (any variant's unblurred AO).  Output: u_ao = blurred AO.
// The window is (2r + 1)² pixels with r = floor(m / 2). For even m its outermost rows and
// columns weigh 1/2: offsets -r and +r fall on the same pattern cell, so every one of the m²
// frame directions gets the same total weight and the result is not shifted by half a pixel.
//     AO(p) = Σ_q b(q - p) w(p, q) AO_raw(q) / Σ_q b(q - p) w(p, q)
// with b the box weights and w = geometric_weight (plane distance and normal similarity).
// Background pixels stay 1 and are never averaged in (their weight is 0).
#include "ao_common.glsl"

layout(set = 0, binding = BINDING_AO_RAW, r32f) uniform readonly image2D u_ao_raw;
layout(set = 0, binding = BINDING_AO, r32f) uniform writeonly image2D u_ao;

float box_weight(int o, int r, bool even) { return (even && abs(o) == r && r > 0) ? 0.5 : 1.0; }

void main() {
    load_params();
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (!in_image(p)) return;
    Surface c = fetch_surface(p);
    if (is_background(c)) { imageStore(u_ao, p, vec4(1.0)); return; }
    const int r = KERNEL_PATTERN / 2;
    const bool even = (KERNEL_PATTERN % 2) == 0;
    float sum = 0.0;
    float weight = 0.0;
    for (int dy = -r; dy <= r; ++dy) {
        for (int dx = -r; dx <= r; ++dx) {
            ivec2 q = p + ivec2(dx, dy);
            if (!in_image(q)) continue;
            float w = box_weight(dx, r, even) * box_weight(dy, r, even)
                    * geometric_weight(c, fetch_surface(q));
            sum += w * imageLoad(u_ao_raw, q).x;
            weight += w;
        }
    }
    imageStore(u_ao, p, vec4(sum / weight));   // weight ≥ 1: the centre always counts
}
