#version 450
// ao_line.comp — separable pass 1 (and the single-axis variants): one line of taps per pixel.
//
// Input:  u_gbuffer, u_frames.
// With half_taps = h the line has k = 2h + 1 taps (HBAO: 2h); single-axis-2k runs it with
// h = k, i.e. twice the taps over the same radius, along the pixel's local ex. What it writes
// is set by the mode:
//   LINE_OCC: u_occ_line = OCC_line,
//     OCC_x(p) = est({p + t · s · ex(p) : t = -h … h})           (the paper's AO_x, §3)
//   LINE_AO: u_ao_raw = 1 - OCC_line                              (single-axis: the line is the result)
//   LINE_SUMS: u_line_sums = the line's polar-weighted sums (weighted-sum estimators):
//     (Σ |t| num_t, Σ |t| den_t), t ≠ 0                           (the two-pass cross-polar)
//   LINE_SUMS_AND_NEAR: those sums, and u_occ_line = the occupancy of the line's three middle
//     taps, (Σ num_t / Σ den_t, t = -1, 0, 1): what a neighbour reads in pass 2 (separable)
// With KERNEL_BENT (EST_BENT_NORMAL; bent.glsl): LINE_AO also writes u_bent_raw = the line's
// bent normal, LINE_OCC u_bent_line = its occluded directions o_x (pass 2 averages it with its own).
#include "ao_common.glsl"
#include "estimator.glsl"
#include "bent.glsl"

layout(set = 0, binding = BINDING_OCC_LINE, r32f) uniform writeonly image2D u_occ_line;
layout(set = 0, binding = BINDING_AO_RAW, r32f) uniform writeonly image2D u_ao_raw;
layout(set = 0, binding = BINDING_LINE_SUMS, rg32f) uniform writeonly image2D u_line_sums;
#if EST_BENT_NORMAL
layout(set = 0, binding = BINDING_BENT_LINE, rgba32f) uniform writeonly image2D u_bent_line;
#endif

// LINE_*: the modes, from build.rs's MODES table (ao_layout.glsl).
const bool WRITES_SUMS = KERNEL_MODE == LINE_SUMS || KERNEL_MODE == LINE_SUMS_AND_NEAR;
// The sums' lines are polar (line_walk.glsl): tap t weighted by |t|, no centre tap.
const bool POLAR = EST_WEIGHTED_SUMS != 0 && WRITES_SUMS;

void on_tap(ivec2 q, Surface tap, int t, vec2 tap_sums) {}
#include "line_walk.glsl"

void main() {
    load_params();
    ivec2 p = invocation_pixel();
    if (!in_image(p)) return;
    Surface c = fetch_surface(p);
    Acc acc = est_begin(c, ivec2(0));
    Acc near = est_begin(c, ivec2(0));
    if (!is_background(c)) {
        ivec2 e = frame_dir(p, 0);
        int s4 = tap_step(c.depth);
        acc = walk_line(p, c, e, s4, KERNEL_HALF_TAPS, POLAR);
        if (KERNEL_MODE == LINE_SUMS_AND_NEAR) near = walk_line(p, c, e, s4, 1, false);
    }
    float occ = is_background(c) ? 0.0 : est_occlusion(acc);
    if (KERNEL_MODE == LINE_AO) imageStore(u_ao_raw, p, vec4(1.0 - occ));
    if (KERNEL_MODE == LINE_OCC) imageStore(u_occ_line, p, vec4(occ));
#if EST_BENT_NORMAL
    // (the guard keeps vb's bisections out of a plan without the bent normal whatever the
    // pipeline compiler does with dead stores)
    vec3 occluded = KERNEL_BENT == 0 || is_background(c) ? vec3(0.0) : est_line_occluded(acc);
    if (KERNEL_MODE == LINE_AO) {
        if (is_background(c)) store_no_bent(p);
        else store_bent(p, occluded, c.normal);
    }
    if (KERNEL_BENT != 0 && KERNEL_MODE == LINE_OCC) imageStore(u_bent_line, p, vec4(occluded, 0.0));
#endif
#if EST_WEIGHTED_SUMS
    if (WRITES_SUMS) imageStore(u_line_sums, p, vec4(acc.sums, 0.0, 0.0));
    if (KERNEL_MODE == LINE_SUMS_AND_NEAR) imageStore(u_occ_line, p, vec4(est_occlusion(near)));
#endif
}
