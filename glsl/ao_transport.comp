#version 450
// ao_transport.comp — separable pass 2: the pixel's own y line, plus the transport of its
// neighbours' pass-1 results.
//
// Input:  u_gbuffer, u_frames, u_occ_line = OCC_x from pass 1 (ao_line.comp, mode 0).
// Output: u_ao_raw = AO, unblurred.
// Pass 2 walks p's local y axis, q_t = p + t · s · ey(p). Each tap is used twice: as a tap of
// p's own y line (OCC_y(p)), and as the neighbour whose x line covers row t of p's k×k window,
// the off-axis cells the two axes alone would miss (Fig. 1). A neighbour's row is trusted as
// much as it is geometrically like p (w_t, geometric_weight in ao_common.glsl), so occlusion
// does not travel across silhouettes:
//   mode 0 (separable):
//     AO(p) = 1 - [OCC_x(p) + OCC_y(p) + Σ_{t≠0} w_t OCC_x(q_t)] / [2 + Σ_{t≠0} w_t]
//     w_t = geometric_weight(p, q_t) · (1 - β_t²),   β_t = t / (h + 1)
// (every neighbour is accumulated, weight 0 or not: on lavapipe, which runs both sides of a
// branch under masks, dropping the branch and hoisting 1/(h+1) saved about 2 ms at k = 21)
// The factor 1 - β² is row t's share of the sphere: a row at lateral offset β R crosses a
// slice of the ball whose volume is ∝ 1 - β², so the outer rows of the window, which the full
// form weights by their short chords, are not over-counted. (Measured: it brings the separable
// form closer to the full one for all three techniques; see the README's ablation.)
//   mode 1 (separable-naive, the paper's "basic form"):
//     AO(p) = 1 - [OCC_x(p) + OCC_y(p)] / 2
#include "ao_common.glsl"
#include "estimator.glsl"

layout(set = 0, binding = 2, r32f) uniform readonly image2D u_occ_line;
layout(set = 0, binding = 3, r32f) uniform writeonly image2D u_ao_raw;

Surface g_centre;
float g_moved_occ = 0.0;     // Σ w_t OCC_x(q_t)
float g_moved_weight = 0.0;  // Σ w_t
float g_inv_rows = 0.0;      // 1 / (h + 1)

void on_tap(ivec2 q, Surface tap, int t) {
    if (KERNEL_MODE != 0 || t == 0) return;   // naive: no transport (compiled out)
    float beta = float(t) * g_inv_rows;
    float w = geometric_weight(g_centre, tap) * (1.0 - beta * beta);   // row t's share
    g_moved_occ += w * imageLoad(u_occ_line, q).x;
    g_moved_weight += w;
}
#include "line_walk.glsl"

void main() {
    load_params();
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (!in_image(p)) return;
    Surface c = fetch_surface(p);
    if (is_background(c)) { imageStore(u_ao_raw, p, vec4(1.0)); return; }
    g_centre = c;
    g_inv_rows = 1.0 / float(KERNEL_HALF_TAPS + 1);

    float occ_x = imageLoad(u_occ_line, p).x;
    ivec2 ey = perp(frame_dir(p, 0));
    float occ_y = est_occlusion(walk_line(p, c, ey, tap_step(c.depth), KERNEL_HALF_TAPS));
    float occ = (occ_x + occ_y + g_moved_occ) / (2.0 + g_moved_weight);
    imageStore(u_ao_raw, p, vec4(1.0 - occ));
}
