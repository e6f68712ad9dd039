#version 450
// ao_cross.comp — the cross forms in one pass: the pixel's own x and y lines, walked by one
// kernel. No neighbour's pass-1 output enters these forms (the cross of 2k taps around P is
// not a separable computation), so nothing is stored between the lines.
//
// Input:  u_gbuffer (the centre; the taps too, or the compact depth chain u_tap_depth),
//         u_frames.  Output: u_ao_raw = AO, unblurred.
// With ex = ex(p), ey = perp(ex), s the tap step and t = ±1 … ±h (t = 0 too where
// EST_CENTER_TAP and the line is not polar):
// mode CROSS_NAIVE (cross-naive, the paper's §3 "basic form"):
//     OCC(p) = (OCC_x(p) + OCC_y(p)) / 2,   OCC_e = est({p + t · s · e})
// mode CROSS_POLAR (cross-polar, weighted-sum estimators): each tap weighted by |t|, the polar
//     area element (line_walk.glsl), both lines summed as one ratio, as the full form sums its grid:
//     OCC(p) = (N_x + N_y) / (D_x + D_y),   (N, D) = Σ_t |t| (num_t, den_t) over each line
// The sums are those of the two-pass form (ao_line.comp then ao_transport.comp's modes 1 and
// 2), added in the same order, so the two images agree to float rounding.
// With KERNEL_BENT (EST_BENT_NORMAL), also u_bent_raw = the two slices' bent normal, from
// (o_x + o_y) / 2 (bent.glsl).
// Background pixels read AO = 1.
#include "ao_common.glsl"
#include "estimator.glsl"
#include "bent.glsl"

layout(set = 0, binding = BINDING_AO_RAW, r32f) uniform writeonly image2D u_ao_raw;

// CROSS_*: the modes, from build.rs's MODES table (ao_layout.glsl).
const bool POLAR = EST_WEIGHTED_SUMS != 0 && KERNEL_MODE == CROSS_POLAR;

void on_tap(ivec2 q, Surface tap, int t, vec2 tap_sums) {}
#include "line_walk.glsl"

void main() {
    load_params();
    ivec2 p = invocation_pixel();
    if (!in_image(p)) return;
    Surface c = fetch_surface(p);
    if (is_background(c)) { imageStore(u_ao_raw, p, vec4(1.0)); store_no_bent(p); return; }
    ivec2 ex = frame_dir(p, 0);
    int s4 = tap_step(c.depth);
    Acc x_line = walk_line(p, c, ex, s4, KERNEL_HALF_TAPS, POLAR);
    Acc y_line = walk_line(p, c, perp(ex), s4, KERNEL_HALF_TAPS, POLAR);
    float occ;
#if EST_WEIGHTED_SUMS
    if (POLAR) {
        vec2 sums = x_line.sums + y_line.sums;
        occ = sums.y > 0.0 ? sums.x / sums.y : 0.0;
    } else
#endif
    {
        occ = (est_occlusion(x_line) + est_occlusion(y_line)) / 2.0;
#if EST_BENT_NORMAL
        if (KERNEL_BENT != 0) store_bent(p, 0.5 * (est_line_occluded(x_line) + est_line_occluded(y_line)), c.normal);
#endif
    }
    imageStore(u_ao_raw, p, vec4(1.0 - occ));
}
