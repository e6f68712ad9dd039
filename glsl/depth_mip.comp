#version 450
// depth_mip.comp — the depth MIP's prefilter: builds G-buffer level l = KERNEL_MODE (1 … L), one
// dispatch a level over that level's texels.
//
// Input:  u_gbuffer (normal, linear depth).
// Output: u_gbuffer_levels[l - 1] (mip level l - 1 of the MIP image).
// Texel c of level l is the G-buffer texel of pixel src_l(c) = min(c·2^l + 2^(l-1), size - 1),
// the middle of the 2^l × 2^l block it stands for: a point sample, as SAO [MHB12] takes, so
// every level holds real surface points with their own normals (ao_common.glsl says how the
// taps pick a level). Every level is sampled from the G-buffer itself, not from the level
// below, so the levels' dispatches need no barrier between them. Texels past ⌈size / 2^l⌉ (the
// padding that keeps every level large enough) are filled the same way, clamped, and never
// read.
#include "ao_common.glsl"

// Indexed by a specialisation constant only: an array of storage images indexed otherwise
// needs a device feature.
layout(set = 0, binding = BINDING_GBUFFER_LEVELS, rgba32f) uniform writeonly image2D u_gbuffer_levels[DEPTH_MIP_LEVELS];

void main() {
    load_params();
    const int level = KERNEL_MODE;
    ivec2 c = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(c, imageSize(u_gbuffer_levels[level - 1])))) return;
    imageStore(u_gbuffer_levels[level - 1], c, imageLoad(u_gbuffer, mip_snap(c << level, level)));
}
