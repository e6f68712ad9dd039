#version 450
// ao_downsample.comp — the half-size G-buffer the AO runs on at --ao-scale 1/2: each texel is one
// G-buffer texel of the 2 × 2 block it stands for, its normal and depth together, chosen by
// KERNEL_MODE (never an average: an averaged depth lies on no surface, an averaged normal is no
// surface's).
//
// Input:  u_gbuffer_full, the frame's G-buffer, W × H.
// Output: u_gbuffer_half, ⌈W/2⌉ × ⌈H/2⌉ (the push block's size): the image every later AO pass
//         of the plan reads as its G-buffer (bound at BINDING_GBUFFER too), so those passes run
//         unchanged at half size.
// Half-size pixel X stands for the full-size pixels 2X + (i, j), i, j ∈ {0, 1}, clamped to the
// image (an odd side's last column or row stands for one). Among those holding geometry (z > 0):
//   DOWNSAMPLE_NEAREST:  the least z;
//   DOWNSAMPLE_FARTHEST: the greatest z;
//   DOWNSAMPLE_CHECKER:  the least where X.x + X.y is even, the greatest where it is odd.
// A tie keeps the first in the order (0,0), (1,0), (0,1), (1,1); a block of background alone
// keeps its (0,0) texel. The half-size surface point is then z times the half-size pixel's view
// ray (its block's centre), at most half a full-size pixel to the side of the texel's own: the
// approximation the half-size AO makes everywhere.
#include "ao_common.glsl"

layout(set = 0, binding = BINDING_GBUFFER_FULL, rgba32f) uniform readonly image2D u_gbuffer_full;
layout(set = 0, binding = BINDING_GBUFFER_HALF, rgba32f) uniform writeonly image2D u_gbuffer_half;

void main() {
    load_params();
    ivec2 x = ivec2(gl_GlobalInvocationID.xy);
    if (!in_image(x)) return;
    ivec2 last = imageSize(u_gbuffer_full) - 1;
    bool nearest = KERNEL_MODE == DOWNSAMPLE_NEAREST || (KERNEL_MODE == DOWNSAMPLE_CHECKER && ((x.x + x.y) & 1) == 0);
    vec4 picked = imageLoad(u_gbuffer_full, min(2 * x, last));
    bool found = picked.w > 0.0;
    for (int i = 1; i < 4; ++i) {
        vec4 g = imageLoad(u_gbuffer_full, min(2 * x + ivec2(i & 1, i >> 1), last));
        if (!(g.w > 0.0)) continue;
        bool better = !found || (nearest ? g.w < picked.w : g.w > picked.w);
        if (better) picked = g;
        found = true;
    }
    imageStore(u_gbuffer_half, x, picked);
}
