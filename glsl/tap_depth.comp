#version 450
// tap_depth.comp — the AO taps' compact depth chain (ao_common.glsl, "Compact taps"): level l =
// KERNEL_MODE (0 … L) of an r32f image, or of an r16f one when built with TAP_CHAIN_R16F; one
// dispatch a level over that level's texels.
//
// Input:  u_gbuffer (its linear depth z, the texel's w).
// Output: u_tap_levels[l] (mip level l of the chain).
// Level 0 texel c holds z at pixel c (deinterleaved, at the pixel of layer ⌊c / tile⌋ at texel
// c mod tile of it: the layers side by side, ao_common.glsl's header); level l ≥ 1 texel c holds z at the depth MIP's source
// pixel src_l(c) = min(c·2^l + 2^(l-1), size - 1), as depth_mip.comp's levels do, so the taps
// that read level l read the same surface as through the depth MIP. Every level is sampled
// from the G-buffer, so the dispatches need no barrier between them. Texels past the image
// (the padding that keeps every level large enough) hold the nearest edge pixel's depth and are
// never read.
// r16f: z is rounded to the nearest half float (ties to even) here, in float arithmetic, and
// the store then converts an exactly representable value, so no driver's rounding mode enters
// (the CPU twin, cpu::half_round, does the same). Depths past 65504 (the largest half) clamp
// there; below 2^-14 (half subnormals) the driver's conversion decides.
#include "ao_common.glsl"

// Indexed by a specialisation constant only: an array of storage images indexed otherwise
// needs a device feature.
#if defined(TAP_CHAIN_R16F)
layout(set = 0, binding = BINDING_TAP_DEPTH_LEVELS, r16f) uniform writeonly image2D u_tap_levels[DEPTH_MIP_LEVELS + 1];
#else
layout(set = 0, binding = BINDING_TAP_DEPTH_LEVELS, r32f) uniform writeonly image2D u_tap_levels[DEPTH_MIP_LEVELS + 1];
#endif

// z rounded to 10 mantissa bits, to nearest, ties to even: add half an ulp of the half float
// (2^12 - 1 plus the kept lowest bit, in units of the float's 2^-23), then drop the 13 low bits.
float half_round(float z) {
    uint b = floatBitsToUint(min(z, 65504.0));
    b += 0xFFFu + ((b >> 13) & 1u);
    return uintBitsToFloat(b & ~0x1FFFu);
}

void main() {
    load_params();
    const int level = KERNEL_MODE;
    ivec2 c = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(c, imageSize(u_tap_levels[level])))) return;
    // deinterleaved (level 0 only): texel c of the layers' tiles holds the pixel invocation_pixel
    // maps it to, the nearest edge pixel where that lies past the image
    ivec2 source = DEINTERLEAVED ? invocation_pixel() : mip_snap(c << level, level);
    float z = imageLoad(u_gbuffer, min(source, pc.size - 1)).w;
#if defined(TAP_CHAIN_R16F)
    z = half_round(z);
#endif
    imageStore(u_tap_levels[level], c, vec4(z));
}
