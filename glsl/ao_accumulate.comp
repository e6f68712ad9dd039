#version 450
// ao_accumulate.comp — temporal accumulation of AO over frames, with reprojection.
//
// Input:  u_gbuffer (this frame), u_ao (mode ACCUMULATE_READS_BLURRED: the blurred AO) or
//         u_ao_raw (the unblurred AO), u_history = (A, c) of the previous frame, u_prev_gbuffer
//         (the previous frame's G-buffer), u_reprojection (this frame's view → the previous
//         frame's view, the previous frame's intrinsics, N, the rejection tolerances, γ and the
//         moving N).
// Output: u_ao_temporal = A_n, the accumulated AO; u_history_out = (A_n, c'), which the host
//         copies into u_history for the next frame (and the previous G-buffer likewise).
//
// For a covered pixel p at P = z · D(p) with normal n (view space of this frame):
//     P' = M P,  n' = M n                                  M: view → previous view
//     s  = (cx' + f' P'.x / z', cy' − f' P'.y / z') − ½     z' = −P'.z > 0; s: previous pixel space
//     moved = (s snapped to a pixel centre where within 1/1024 of one, per axis) ≠ p
// A history texel q counts only when the previous frame saw p's surface there (else it is a
// disocclusion):
//     valid(q) = covered(q) ∧ |(Q' − P') · n'| ≤ τ ∧ n_q · n' ≥ τ_n,  Q' = z_q D'(q)
//     τ = τ_d R                                   (fixed)
//     τ = τ_f z' / (f' max(|n' · P'| / |P'|, ¼))   (ACCUMULATE_FOOTPRINT: τ_f pixel footprints
//                                                  on p's tangent plane at its previous depth)
// The history is read at s bilinearly over the valid texels of the 2 × 2 around it:
//     (H, c) = Σ_valid b_q (A_q, c_q) / Σ_valid b_q,      none valid (or z' ≤ 0): c = 0
// With ACCUMULATE_CATMULL_ROM, H is the Catmull-Rom interpolation over the 4 × 4 around s
// (Karis 2014), held to the AO's range [0, 1], where s is off a pixel centre and every texel of
// nonzero weight is valid (else the bilinear H; c is always the bilinear one). Not held to the
// 2 × 2's range: that would cut the peaks the filter is there to keep (docs/findings.md); the
// clip bounds its ringing where a clip is on. A fraction within 1/1024 of a
// pixel centre snaps to it, so a still camera and a shift by whole pixels read each history
// texel alone, unfiltered, with either filter.
// The history is then bounded by this frame's input over p's covered 3 × 3 neighbourhood N(p):
//     ACCUMULATE_CLAMP:          H ← clamp(H, min N(p), max N(p))              (every pixel)
//     ACCUMULATE_VARIANCE_CLIP:  H ← clamp(H, μ − γσ, μ + γσ)   where p moved (Salvi 2016)
// with μ, σ the neighbourhood's mean and standard deviation; Δ = |H before − H after|, and
// β the box's half width, at least β₀ = 1/1024. Then
//     N_p = N, or with ACCUMULATE_ADAPTIVE where p moved N_p = N_moving and c ← c β / (β + Δ)
// (β₀: a flat neighbourhood has β = 0, where a history a rounding away from it would restart;
// an AO difference below 1/1024 is no sign of a stale history.)
//     w = max(1 / (c + 1), 1 / N_p),   A_n = (1 − w) H + w a_n,   c' = min(c + 1, N_p)
// so a pixel without history (c = 0) takes this frame's AO, and the first N frames of a still
// camera are their running mean with every option but the min–max clamp (which bounds a still
// pixel's history too). Background: A = 1, c' = 0.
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
    vec4 adapt;                // (γ, τ_f, N_moving, 0)
} u_reprojection;

const float SNAP = 1.0 / 1024.0;
const float CLIP_SCALE_FLOOR = 1.0 / 1024.0;   // β₀

float input_ao(ivec2 q) {
    if ((KERNEL_MODE & ACCUMULATE_READS_BLURRED) != 0) return imageLoad(u_ao, q).x;
    return imageLoad(u_ao_raw, q).x;
}

// A fraction within SNAP of 0 or 1 becomes exactly that.
float snap(float f) { return f < SNAP ? 0.0 : (f > 1.0 - SNAP ? 1.0 : f); }

// Catmull-Rom weights of the texels at −1, 0, 1, 2 for a fraction t ∈ [0, 1]: at t = 0 exactly
// (0, 1, 0, 0); they sum to 1 and reproduce a linear function.
vec4 catmull_rom(float t) {
    return vec4(t * (-0.5 + t * (1.0 - 0.5 * t)),
                1.0 + t * t * (-2.5 + 1.5 * t),
                t * (0.5 + t * (2.0 - 1.5 * t)),
                t * t * (-0.5 + 0.5 * t));
}

// p's surface, reprojected: where it lies in the previous frame.
struct Reprojected {
    vec3 p1;      // P'
    vec3 n1;      // n'
    vec2 s;       // previous pixel space
    float tau;    // the plane distance a valid texel may have
};

// Whether history texel q saw p's surface.
bool valid_texel(Reprojected r, ivec2 q) {
    if (!in_image(q)) return false;
    vec4 g = imageLoad(u_prev_gbuffer, q);
    if (!(g.w > 0.0)) return false;
    vec3 k = u_reprojection.previous_intrinsics.xyz;
    vec2 d = (vec2(q) + 0.5 - k.yz) * k.x;
    vec3 q1 = g.w * vec3(d.x, -d.y, -1.0);
    bool near_plane = abs(dot(q1 - r.p1, r.n1)) <= r.tau;
    bool same_facing = dot(g.xyz, r.n1) >= u_reprojection.history.w;
    return near_plane && same_facing;
}

// The reprojected history (H, c, moved) at p: c = 0 where there is none, moved 1 where p's
// surface lies off p's own centre in the previous frame (0 where it has no place there).
vec3 reprojected_history(Surface c, ivec2 p) {
    if (u_reprojection.history.x <= 0.0) return vec3(0.0);
    Reprojected r;
    r.p1 = (u_reprojection.to_previous * vec4(c.pos, 1.0)).xyz;
    r.n1 = (u_reprojection.to_previous * vec4(c.normal, 0.0)).xyz;
    float z1 = -r.p1.z;
    if (!(z1 > 0.0)) return vec3(0.0);
    vec3 k = u_reprojection.previous_intrinsics.xyz;   // (1 / f', cx', cy')
    r.s = vec2(k.y + r.p1.x / (z1 * k.x), k.z - r.p1.y / (z1 * k.x)) - 0.5;
    r.tau = u_reprojection.history.z;
    if ((KERNEL_MODE & ACCUMULATE_FOOTPRINT) != 0) {
        float facing = max(abs(dot(r.n1, r.p1)) / length(r.p1), 0.25);
        r.tau = u_reprojection.adapt.y * z1 * k.x / facing;
    }
    vec2 base = floor(r.s);
    vec2 f = vec2(snap(r.s.x - base.x), snap(r.s.y - base.y));
    float moved = any(notEqual(base + f, vec2(p))) ? 1.0 : 0.0;
    vec3 sum = vec3(0.0);   // (Σ b A, Σ b c, Σ b)
    for (int dy = 0; dy <= 1; ++dy) {
        for (int dx = 0; dx <= 1; ++dx) {
            float b = (dx == 1 ? f.x : 1.0 - f.x) * (dy == 1 ? f.y : 1.0 - f.y);
            ivec2 q = ivec2(base) + ivec2(dx, dy);
            if (b <= 0.0 || !valid_texel(r, q)) continue;
            vec2 h = imageLoad(u_history, q).xy;
            sum += vec3(b * h.x, b * h.y, b);
        }
    }
    if (!(sum.z > 1e-3)) return vec3(0.0, 0.0, moved);
    vec2 h = sum.xy / sum.z;
    bool off_centre = f.x > 0.0 && f.x < 1.0 || f.y > 0.0 && f.y < 1.0;
    if ((KERNEL_MODE & ACCUMULATE_CATMULL_ROM) != 0 && off_centre) {
        vec4 wx = catmull_rom(f.x), wy = catmull_rom(f.y);
        float value = 0.0, weight = 0.0;
        bool complete = true;
        for (int j = 0; j < 4 && complete; ++j) {
            for (int i = 0; i < 4; ++i) {
                float b = wx[i] * wy[j];
                if (b == 0.0) continue;
                ivec2 q = ivec2(base) + ivec2(i - 1, j - 1);
                if (!valid_texel(r, q)) { complete = false; break; }
                value += b * imageLoad(u_history, q).x;
                weight += b;
            }
        }
        if (complete) h.x = clamp(value / weight, 0.0, 1.0);
    }
    return vec3(h, moved);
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
    vec3 reprojected = reprojected_history(c, p);
    vec2 h = reprojected.xy;
    bool moved = reprojected.z > 0.0;
    bool clips = (KERNEL_MODE & ACCUMULATE_CLAMP) != 0 || ((KERNEL_MODE & ACCUMULATE_VARIANCE_CLIP) != 0 && moved);
    if (clips && h.y > 0.0) {
        // The input over p's covered 3 × 3 neighbourhood: min, max, and the sums of its
        // differences d = v − a from p's own value, Σ d, Σ d², count. (Shifted by a, the
        // variance Σ d² / n − (Σ d / n)² does not cancel as E[v²] − μ² would, which rounds apart
        // on the GPU and the CPU twin.)
        float lo = a, hi = a, d1 = 0.0, d2 = 0.0, count = 0.0;
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                ivec2 q = p + ivec2(dx, dy);
                if (!in_image(q) || !(imageLoad(u_gbuffer, q).w > 0.0)) continue;
                float v = input_ao(q);
                lo = min(lo, v);
                hi = max(hi, v);
                d1 += v - a;
                d2 += (v - a) * (v - a);
                count += 1.0;
            }
        }
        if ((KERNEL_MODE & ACCUMULATE_VARIANCE_CLIP) != 0) {
            float shift = d1 / count;
            float mean = a + shift;
            float sigma = sqrt(max(d2 / count - shift * shift, 0.0));
            lo = mean - u_reprojection.adapt.x * sigma;
            hi = mean + u_reprojection.adapt.x * sigma;
        }
        float clipped = clamp(h.x, lo, hi);
        if ((KERNEL_MODE & ACCUMULATE_ADAPTIVE) != 0) {
            float half_width = max(0.5 * (hi - lo), CLIP_SCALE_FLOOR);
            float moved_by = abs(h.x - clipped);
            if (moved && moved_by > 0.0) h.y *= half_width / (half_width + moved_by);
        }
        h.x = clipped;
    }
    float n = u_reprojection.history.y;
    if ((KERNEL_MODE & ACCUMULATE_ADAPTIVE) != 0 && moved) n = u_reprojection.adapt.z;
    float w = max(1.0 / (h.y + 1.0), 1.0 / n);
    float accumulated = h.x * (1.0 - w) + a * w;
    imageStore(u_ao_temporal, p, vec4(accumulated));
    imageStore(u_history_out, p, vec4(accumulated, min(h.y + 1.0, n), 0.0, 0.0));
}
