#version 450
// ao_transport.comp — separable pass 2: the pixel's own y line, combined with its own pass-1 x
// line and with what its neighbours' pass-1 lines say (the transport).
//
// Input:  u_gbuffer, u_frames, and pass 1's output (ao_line.comp): u_occ_line and/or
//         u_line_sums, as the mode needs.  Output: u_ao_raw = AO, unblurred.
// Pass 2 walks p's local y axis, q_t = p + t · s · ey(p), t = ±1 … ±h. Each tap is used twice:
// as a tap of p's own y line, and as the neighbour whose pass-1 line the transport reads.
//
// mode 0 (separable), weighted-sum estimators (Crytek, VO): the polar cross with transport.
//     The cross (p's x and y lines, each tap weighted by |t|, see line_walk.glsl) is an unbiased
//     sample of p's window: with the frame drawn uniformly, tap t stands for the cell of the
//     disc at radius |t| steps, one step wide and a quarter of the circumference long. The full
//     form's share of that cell is |t| den_t. Its occupancy n_t / den_t comes from p's own tap,
//     and, where the neighbour q_t is like p and its pass-1 line runs inside the cell, from
//     the neighbour's line too: its middle three taps (written by pass 1 as `near`, the
//     occupancy of q_t's neighbourhood along ex(q_t)) lie in the cell when |t| ≥ 2 and ex(q_t)
//     is within 30° of the cell's long side (|ey(p) · ex(q_t)| ≤ 1/2). Blended by geometric
//     similarity w_t, the cell's numerator becomes
//         |t| [ num_t + u_t w_t (den_t · near(q_t) - num_t) ],   u_t = [|t| ≥ 2, |ey·ex(q_t)| ≤ 1/2]
//     and the window's occlusion is one ratio of sums, as in the full form:
//         OCC(p) = (N_x + N_y + Σ_t |t| u_t w_t (den_t near(q_t) - num_t)) / (D_x + D_y)
//     with (N_x, D_x) = u_line_sums(p) and (N_y, D_y) the polar sums of p's y line. Where the
//     neighbour is not like p (w_t = 0: across a silhouette or a crease) the cell keeps p's own
//     tap: no row of the window is dropped.
// mode 0 (separable), horizon estimators (HBAO): its full form is a star of lines through P,
//     and a neighbour's line is a line of that star only where it passes next to P. So the two
//     adjacent neighbours' lines (t = ±1, one step away) count as two more lines of p's star:
//         OCC(p) = (OCC_x(p) + OCC_y(p) + Σ_{t=±1} w_t OCC_x(q_t)) / (2 + Σ_{t=±1} w_t)
// mode 1 (cross-naive in two passes, the paper's "basic form"; ao_cross.comp is its one pass):
//     OCC(p) = (OCC_x(p) + OCC_y(p)) / 2
// mode 2 (cross-polar in two passes), weighted-sum estimators: the polar cross, no transport:
//     OCC(p) = (N_x + N_y) / (D_x + D_y)
// mode 3 (separable-whole-lines, the paper's transport read literally): each neighbour's whole line stands
//     for row t of p's window, weighted by similarity and by the row's share of the ball:
//     OCC(p) = (OCC_x(p) + OCC_y(p) + Σ_{t≠0} w_t OCC_x(q_t)) / (2 + Σ_{t≠0} w_t),
//     w_t = geometric_weight(p, q_t) · (1 - β_t²),   β_t = t / (h + 1)
// w = geometric_weight (ao_common.glsl) throughout. docs/shaders.md gives the measurements
// behind each choice.
// With KERNEL_BENT (EST_BENT_NORMAL, horizon estimators): u_bent_raw = the bent normal of the
// same lines with the same weights as the OCC, from their occluded directions (bent.glsl):
// (o_x(p) + o_y(p) + Σ w_t o_x(q_t)) / (2 + Σ w_t) (modes 0 and 3; mode 1 without the
// neighbours), pass 1's o_x read from u_bent_line.
#include "ao_common.glsl"
#include "estimator.glsl"
#include "bent.glsl"

layout(set = 0, binding = BINDING_OCC_LINE, r32f) uniform readonly image2D u_occ_line;
layout(set = 0, binding = BINDING_AO_RAW, r32f) uniform writeonly image2D u_ao_raw;
layout(set = 0, binding = BINDING_LINE_SUMS, rg32f) uniform readonly image2D u_line_sums;
#if EST_BENT_NORMAL
layout(set = 0, binding = BINDING_BENT_LINE, rgba32f) uniform readonly image2D u_bent_line;
#endif

// TRANSPORT_*: the modes, from build.rs's MODES table (ao_layout.glsl).

// A polar-weighted y walk for the weighted-sum forms; a plain one for the others.
const bool POLAR = EST_WEIGHTED_SUMS != 0 && (KERNEL_MODE == TRANSPORT_SEPARABLE || KERNEL_MODE == TRANSPORT_POLAR);

Surface g_centre;
ivec2 g_ey;                  // ey(p), in the frame table's 1/4096 units
float g_moved = 0.0;         // the transport's numerator term
float g_moved_weight = 0.0;  // the transport's weights (modes 0 for HBAO, 3)
float g_inv_rows = 0.0;      // 1 / (h + 1)
vec3 g_moved_occluded = vec3(0.0);   // Σ w_t o_x(q_t): the neighbours' lines' occluded directions (KERNEL_BENT)

void on_tap(ivec2 q, Surface tap, int t, vec2 tap_sums) {
    if (t == 0) return;
    if (KERNEL_MODE == TRANSPORT_SEPARABLE && EST_WEIGHTED_SUMS != 0) {
        // cell transport (the loop is unrolled, so abs(t) >= 2 is decided at compile time)
        if (abs(t) >= 2) {
            // |ey(p) · ex(q)| ≤ 1/2, exactly, in integer units of 2^-24 (CELL_COS_LIMIT: build.rs)
            ivec2 ex_q = frame_dir(q, 0);
            bool in_cell = abs(g_ey.x * ex_q.x + g_ey.y * ex_q.y) <= CELL_COS_LIMIT;
            float w = in_cell ? geometric_weight(g_centre, tap) : 0.0;
            float near = imageLoad(u_occ_line, q).x;
            g_moved += float(abs(t)) * w * (tap_sums.y * near - tap_sums.x);
        }
    } else if (KERNEL_MODE == TRANSPORT_SEPARABLE) {
        if (abs(t) == 1) {
            float w = geometric_weight(g_centre, tap);
            g_moved += w * imageLoad(u_occ_line, q).x;
            g_moved_weight += w;
#if EST_BENT_NORMAL
            if (KERNEL_BENT != 0) g_moved_occluded += w * imageLoad(u_bent_line, q).xyz;
#endif
        }
    } else if (KERNEL_MODE == TRANSPORT_WHOLE_LINES) {
        float beta = float(t) * g_inv_rows;
        float w = geometric_weight(g_centre, tap) * (1.0 - beta * beta);   // row t's share
        g_moved += w * imageLoad(u_occ_line, q).x;
        g_moved_weight += w;
#if EST_BENT_NORMAL
        if (KERNEL_BENT != 0) g_moved_occluded += w * imageLoad(u_bent_line, q).xyz;
#endif
    }
}
#include "line_walk.glsl"

void main() {
    load_params();
    ivec2 p = invocation_pixel();
    if (!in_image(p)) return;
    Surface c = fetch_surface(p);
    if (is_background(c)) { imageStore(u_ao_raw, p, vec4(1.0)); store_no_bent(p); return; }
    g_centre = c;
    g_inv_rows = 1.0 / float(KERNEL_HALF_TAPS + 1);
    ivec2 ey = perp(frame_dir(p, 0));
    g_ey = ey;

    Acc y_line = walk_line(p, c, ey, tap_step(c.depth), KERNEL_HALF_TAPS, POLAR);
    float occ;
#if EST_WEIGHTED_SUMS
    if (POLAR) {
        vec2 sums = imageLoad(u_line_sums, p).xy + y_line.sums;
        occ = sums.y > 0.0 ? (sums.x + g_moved) / sums.y : 0.0;
    } else
#endif
    {
        float occ_x = imageLoad(u_occ_line, p).x;
        float occ_y = est_occlusion(y_line);
        occ = (occ_x + occ_y + g_moved) / (2.0 + g_moved_weight);
#if EST_BENT_NORMAL
        if (KERNEL_BENT != 0) store_bent(p, (imageLoad(u_bent_line, p).xyz + est_line_occluded(y_line) + g_moved_occluded) / (2.0 + g_moved_weight), c.normal);
#endif
    }
    imageStore(u_ao_raw, p, vec4(1.0 - occ));
}
