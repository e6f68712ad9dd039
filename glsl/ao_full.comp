#version 450
// ao_full.comp — the non-separable reference: about k² taps per pixel.
//
// Input:  u_gbuffer (normal, linear depth), u_frames (per-cell directions).
// Output: u_ao_raw = AO = 1 - OCC, unblurred.
// Layout, per the technique (see estimator.glsl):
//   grid (Crytek, VO): the k×k window of Eq. (1), taps q = p + s·(a·ex + b·ey), a, b ∈ [-h, h],
//       all accumulated into one estimate:  AO(p) = 1 - est(∪ taps)
//   star (HBAO, GTAO): k lines through p at angles θ_c + jπ/k (dir_count = k), k-1 taps each,
//       combined as the estimator says (est_line_sums: HBAO the mean of their OCC, GTAO their
//       occluded share of the cosine-weighted visibility, Σ occluded / Σ open):
//       AO(p) = 1 - Σ_j num(e_j) / Σ_j weight(e_j)
// With KERNEL_BENT (a star estimator with EST_BENT_NORMAL), also u_bent_raw = the bent normal
// of the star, from the mean of its lines' occluded directions (bent.glsl).
// Background pixels read AO = 1.
#include "ao_common.glsl"
#include "estimator.glsl"
#include "bent.glsl"
// The star sums its lines with est_line_sums, which only the estimators without weighted sums
// define; build.rs's TECHNIQUES refuses a weighted star, and so does this.
#if EST_STAR_LAYOUT && EST_WEIGHTED_SUMS
#error "ao_full.comp: a star layout needs an estimator without weighted sums (est_line_sums)"
#endif

layout(set = 0, binding = BINDING_AO_RAW, r32f) uniform writeonly image2D u_ao_raw;

void on_tap(ivec2 q, Surface tap, int t, vec2 tap_sums) {}
#include "line_walk.glsl"

void main() {
    load_params();
    ivec2 p = invocation_pixel();
    if (!in_image(p)) return;
    Surface c = fetch_surface(p);
    if (is_background(c)) { imageStore(u_ao_raw, p, vec4(1.0)); store_no_bent(p); return; }

    int s4 = tap_step(c.depth);
    const int h = KERNEL_HALF_TAPS;
    float occ;
#if EST_STAR_LAYOUT
    vec2 sums = vec2(0.0);   // the lines' (numerator, weight): est_line_sums
    vec3 occluded = vec3(0.0);   // Σ_j o(e_j)
    for (int j = 0; j < KERNEL_DIR_COUNT; ++j) {
        Acc line = walk_line(p, c, frame_dir(p, j), s4, h, false);
        sums += est_line_sums(line);
#if EST_BENT_NORMAL
        if (KERNEL_BENT != 0) occluded += est_line_occluded(line);
#endif
    }
    occ = sums.y > 0.0 ? sums.x / sums.y : 0.0;
    store_bent(p, occluded * (1.0 / float(KERNEL_DIR_COUNT)), c.normal);
#else
    ivec2 ex = s4 * frame_dir(p, 0);
    ivec2 ey = perp(ex);
    Acc acc = est_begin(c, ex);
    for (int b = -h; b <= h; ++b) {
        [[unroll]] for (int a = -h; a <= h; ++a) {   // as the line walk (line_walk.glsl)
            int level = mip_level(max(abs(a), abs(b)) * s4);
            ivec2 q = mip_snap(tap_pixel(p, a * ex + b * ey), level);
            est_tap(acc, c, q, fetch_tap(q, level), 0);
        }
    }
    occ = est_occlusion(acc);
#endif
    imageStore(u_ao_raw, p, vec4(1.0 - occ));
}
