#version 450
// ao_accumulate.comp — temporal accumulation of AO over frames, with reprojection.
//
// Input:  u_gbuffer (this frame), u_ao (mode ACCUMULATE_READS_BLURRED: the blurred AO) or
//         u_ao_raw (the unblurred AO), u_history = (A, c) of the previous frame, u_prev_gbuffer
//         (the previous frame's G-buffer), u_reprojection (this frame's view → the previous
//         frame's view, the previous frame's intrinsics, N and the rejection tolerances).
// Output: u_ao_temporal = A_n, the accumulated AO; u_history_out = (A_n, c'), which the host
//         copies into u_history for the next frame (and the previous G-buffer likewise).
//
// For a covered pixel p at P = z · D(p) with normal n (view space of this frame):
//     P' = M P,  n' = M n                                  M: view → previous view
//     s  = (cx' + f' P'.x / z', cy' − f' P'.y / z') − ½     z' = −P'.z > 0; s: previous pixel space
// The history is read bilinearly at s: each of the four pixels q around s, weight b_q, counts
// only when the previous frame saw p's surface there (else it is a disocclusion):
//     valid(q) = covered(q) ∧ |(Q' − P') · n'| ≤ τ_d R ∧ n_q · n' ≥ τ_n,  Q' = z_q D'(q)
//     (H, c) = Σ_valid b_q (A_q, c_q) / Σ_valid b_q,      none valid (or z' ≤ 0): c = 0
// A fraction within 1/1024 of a pixel centre snaps to it, so a still camera and a shift by
// whole pixels read each history texel alone, unfiltered. With ACCUMULATE_CLAMP the history is
// clamped to the min–max of the input over p's covered 3 × 3 neighbourhood. Then
//     w = max(1 / (c + 1), 1 / N),   A_n = (1 − w) H + w a_n,   c' = min(c + 1, N)
// so a pixel without history (c = 0) takes this frame's AO, and the first N frames of a still
// camera are their running mean. Background: A = 1, c' = 0.
#include "ao_common.glsl"

layout(set = 0, binding = BINDING_AO_RAW, r32f) uniform readonly image2D u_ao_raw;
layout(set = 0, binding = BINDING_AO, r32f) uniform readonly image2D u_ao;
layout(set = 0, binding = BINDING_AO_TEMPORAL, r32f) uniform writeonly image2D u_ao_temporal;
layout(set = 0, binding = BINDING_HISTORY, rg32f) uniform readonly image2D u_history;
layout(set = 0, binding = BINDING_HISTORY_OUT, rg32f) uniform writeonly image2D u_history_out;
layout(set = 0, binding = BINDING_PREV_GBUFFER, rgba32f) uniform readonly image2D u_prev_gbuffer;
layout(set = 0, binding = BINDING_REPROJECTION, std140) uniform Reprojection {
    mat4 to_previous;          // this frame's view space → the previous frame's
    vec4 previous_intrinsics;  // (1 / f', cx', cy', 0)
    vec4 history;              // (has history, N, τ_d R, τ_n)
} u_reprojection;

const float SNAP = 1.0 / 1024.0;

float input_ao(ivec2 q) {
    if ((KERNEL_MODE & ACCUMULATE_READS_BLURRED) != 0) return imageLoad(u_ao, q).x;
    return imageLoad(u_ao_raw, q).x;
}

// A fraction within SNAP of 0 or 1 becomes exactly that.
float snap(float f) { return f < SNAP ? 0.0 : (f > 1.0 - SNAP ? 1.0 : f); }

// The reprojected history (H, c) at p; c = 0 where there is none.
vec2 reprojected_history(Surface c) {
    if (u_reprojection.history.x <= 0.0) return vec2(0.0);
    vec3 p1 = (u_reprojection.to_previous * vec4(c.pos, 1.0)).xyz;
    vec3 n1 = (u_reprojection.to_previous * vec4(c.normal, 0.0)).xyz;
    float z1 = -p1.z;
    if (!(z1 > 0.0)) return vec2(0.0);
    vec3 k = u_reprojection.previous_intrinsics.xyz;   // (1 / f', cx', cy')
    vec2 s = vec2(k.y + p1.x / (z1 * k.x), k.z - p1.y / (z1 * k.x)) - 0.5;
    vec2 base = floor(s);
    vec2 f = vec2(snap(s.x - base.x), snap(s.y - base.y));
    vec3 sum = vec3(0.0);   // (Σ b A, Σ b c, Σ b)
    for (int dy = 0; dy <= 1; ++dy) {
        for (int dx = 0; dx <= 1; ++dx) {
            float b = (dx == 1 ? f.x : 1.0 - f.x) * (dy == 1 ? f.y : 1.0 - f.y);
            ivec2 q = ivec2(base) + ivec2(dx, dy);
            if (b <= 0.0 || !in_image(q)) continue;
            vec4 g = imageLoad(u_prev_gbuffer, q);
            if (!(g.w > 0.0)) continue;
            vec2 d = (vec2(q) + 0.5 - k.yz) * k.x;
            vec3 q1 = g.w * vec3(d.x, -d.y, -1.0);
            bool near_plane = abs(dot(q1 - p1, n1)) <= u_reprojection.history.z;
            bool same_facing = dot(g.xyz, n1) >= u_reprojection.history.w;
            if (!(near_plane && same_facing)) continue;
            vec2 h = imageLoad(u_history, q).xy;
            sum += vec3(b * h.x, b * h.y, b);
        }
    }
    if (!(sum.z > 1e-3)) return vec2(0.0);
    return sum.xy / sum.z;
}

void main() {
    load_params();
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (!in_image(p)) return;
    Surface c = fetch_surface(p);
    if (is_background(c)) {
        imageStore(u_ao_temporal, p, vec4(1.0));
        imageStore(u_history_out, p, vec4(1.0, 0.0, 0.0, 0.0));
        return;
    }
    float a = input_ao(p);
    vec2 h = reprojected_history(c);
    if ((KERNEL_MODE & ACCUMULATE_CLAMP) != 0 && h.y > 0.0) {
        float lo = a, hi = a;
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                ivec2 q = p + ivec2(dx, dy);
                if (!in_image(q) || !(imageLoad(u_gbuffer, q).w > 0.0)) continue;
                float v = input_ao(q);
                lo = min(lo, v);
                hi = max(hi, v);
            }
        }
        h.x = clamp(h.x, lo, hi);
    }
    float n = u_reprojection.history.y;
    float w = max(1.0 / (h.y + 1.0), 1.0 / n);
    float accumulated = h.x * (1.0 - w) + a * w;
    imageStore(u_ao_temporal, p, vec4(accumulated));
    imageStore(u_history_out, p, vec4(accumulated, min(h.y + 1.0, n), 0.0, 0.0));
}
