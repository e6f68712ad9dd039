// estimator_gtao.glsl — ground-truth-based AO [JWPJ16]: cosine-weighted visibility, integrated in
// closed form between two horizons per slice (Jimenez, Wu, Pesce, Jarabo, "Practical Real-Time
// Strategies for Accurate Indirect Occlusion", 2016).
//
// A line through p in screen direction e is one slice (slice.glsl: the plane S, the angle γ of
// P's projected normal n_p from V, â_open). Each side of the line has a horizon: the highest
// elevation ε of its taps above the tangent line of S (the tangent plane seen in the slice),
// sin ε_t = (Q_t - P)·n / (|Q_t - P| |n_p|) (for a tap in S, (Q - P)·n = (Q - P)·n_p), no lower
// than the tangent itself (ε ≥ 0). So side 0 (taps at +t) has its horizon at h0 = γ + π/2 - ε0
// and side 1 at h1 = γ - π/2 + ε1, and the slice's visibility is the paper's Eq. (10),
//     â = (|n_p| / 4) Σ_{h ∈ {h0, h1}} (-cos(2h - γ) + cos γ + 2 h sin γ)
//       = (|n_p| / 4) (cos(γ - 2ε0) + cos(γ + 2ε1) + 2 cos γ + (4γ - 2ε0 + 2ε1) sin γ),
// written with the horizons' sines and cosines, so that only γ, ε0 and ε1 need an inverse
// (`gtao_asin`, a polynomial the CPU twin computes alike). With both horizons on the tangent
// line, â = â_open. A line's OCC is its occluded visibility over the pixel's mean open one,
// (â_open - â) / D(P) (slice.glsl says why not over its own â_open): one line over an open
// plane reads exactly unoccluded at every view angle, whatever the pixel rounding of its taps
// (they all have (Q - P)·n = 0). The full form's star combines its k slices as
// Σ (â_open - â) / Σ â_open (est_line_sums), which takes it to the integral itself as k grows.
//
// Falloff: the truths cut rays at R. A tap counts fully up to 0.95 R and not at all beyond R,
// its elevation blended towards the tangent in between (a continuous step, so that the GPU and
// the CPU twin cannot fall on two sides of a hard cut).
//
// What the separable forms transport for GTAO: a neighbour's x line is another slice only if it
// passes through P; so, as for HBAO, the transport (ao_transport.comp) counts the two adjacent
// neighbours' lines, one step away, as two more slices of p's star, each carrying its own
// occluded share (OCC), weighted by similarity. Nothing else of a neighbour's slice is p's.

// Shape (build.rs's TECHNIQUES): P is the slice's apex, not a tap; the full form is a star of
// k slices; no weighted sums.
#include "slice.glsl"

struct Acc {
    Slice slice;
    float mean_open;       // D(P) (slice.glsl); the star does not read it
    vec2  sin_horizon;     // per side, sin ε of the highest tap so far (0: the tangent)
};

Acc est_begin(Surface c, ivec2 e) {
    Acc acc;
    acc.slice = slice_begin(c, e);
    acc.mean_open = slice_mean_open(c, acc.slice.view);
    acc.sin_horizon = vec2(0.0);
    return acc;
}

void est_tap(inout Acc acc, Surface c, ivec2 q, Surface tap, int side) {
    vec3 v = tap.pos - c.pos;
    float d = length(v);
    float sin_e = min(dot(v, c.normal) / max(d, 1e-30) * acc.slice.inv_projected, 1.0);
    float falloff = clamp((pc.radius - d) * (1.0 / (0.05 * pc.radius)), 0.0, 1.0);
    // selects, not early returns (see estimator_hbao.glsl): background and P itself raise nothing
    bool counts = !is_background(tap) && d > 0.0;
    acc.sin_horizon[side] = counts ? max(acc.sin_horizon[side], sin_e * falloff) : acc.sin_horizon[side];
}

vec2 est_line_sums(Acc acc) {
    float cg = acc.slice.cos_gamma;
    float sg = acc.slice.sin_gamma;
    float gamma = acc.slice.gamma;
    vec2 s = acc.sin_horizon;
    vec2 c = sqrt(max(1.0 - s * s, 0.0));
    vec2 eps = vec2(gtao_asin(s.x), gtao_asin(s.y));
    // cos(γ - 2ε0) and cos(γ + 2ε1), from cos 2ε = 1 - 2 sin²ε and sin 2ε = 2 sin ε cos ε
    float arc0 = cg * (1.0 - 2.0 * s.x * s.x) + sg * (2.0 * s.x * c.x);
    float arc1 = cg * (1.0 - 2.0 * s.y * s.y) - sg * (2.0 * s.y * c.y);
    float visible = acc.slice.projected * 0.25 * (arc0 + arc1 + 2.0 * cg + (4.0 * gamma - 2.0 * eps.x + 2.0 * eps.y) * sg);
    float open = slice_open(acc.slice);
    return vec2(max(open - visible, 0.0), open);
}

float est_occlusion(Acc acc) { return slice_occlusion(est_line_sums(acc), acc.mean_open); }

// The line's occluded directions (bent.glsl): the cosine-weighted sum of the directions the
// horizons hide, o = b(open) - b(horizons) in slice.glsl's closed form.
vec3 est_line_occluded(Acc acc) { return slice_bent(acc.slice, vec2(0.0)) - slice_bent(acc.slice, acc.sin_horizon); }
