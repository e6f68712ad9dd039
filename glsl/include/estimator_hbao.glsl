// estimator_hbao.glsl — horizon-based AO [BSD08].
//
// Along each half-line (side 0: +t, side 1: -t) the taps are visited outwards, t = 1 … h. The
// elevation of tap Q above P's tangent plane is sin h_t = (Q - P)·n / |Q - P| (the tangent angle
// of [BSD08] is folded in by measuring from the tangent plane). Each time the horizon rises, the
// rise is added, attenuated by the falloff W(r) = 1 - r²/R²:
//     AO_dir = Σ_t W(r_t) · (sin h_t - sin h_{t-1}),   sin h_0 = sin(bias)      ([BSD08] Eq. 3)
// A line's occlusion is the mean of its two half-lines, normalised by 1 - sin(bias) so that a
// fully blocked direction reads 1. The full form is a star of k lines through P (k directions
// × (k - 1) taps); the separable forms use two of its lines, ex and ey. A line's OCC is not a
// sum over its taps (the horizon is a running maximum), so HBAO is not a weighted-sum
// estimator: no polar weights, and lines combine as a mean of their OCC.

// Shape (build.rs's TECHNIQUES): P itself is the horizon's origin, not a tap; the full form is
// a star; no weighted sums.
const float HBAO_SIN_BIAS = 0.1;      // ignore horizons lower than ~5.7° (tessellation noise)

struct Acc { vec2 sin_horizon; vec2 ao; };

Acc est_begin(Surface c, ivec2 e) { return Acc(vec2(HBAO_SIN_BIAS), vec2(0.0)); }

// A tap raises the horizon when it is geometry (not background), not P itself (a sub-pixel
// radius puts taps on P), within R, and higher than the horizon so far. Written as selects,
// not early returns: on lavapipe each divergent branch is a test of all lanes and a jump
// (docs/shaders.md, "Writing these kernels for lavapipe").
void est_tap(inout Acc acc, Surface c, ivec2 q, Surface tap, int side) {
    vec3 v = tap.pos - c.pos;
    float r2 = dot(v, v);
    float r2_rel = r2 * (1.0 / (pc.radius * pc.radius));
    float sin_h = dot(v, c.normal) * inversesqrt(max(r2, 1e-30));   // finite where r2 = 0
    float rise = sin_h - acc.sin_horizon[side];
    bool raises = !is_background(tap) && r2 > 0.0 && r2_rel < 1.0 && rise > 0.0;
    acc.ao[side] += raises ? (1.0 - r2_rel) * rise : 0.0;
    acc.sin_horizon[side] = raises ? sin_h : acc.sin_horizon[side];
}

float est_occlusion(Acc acc) { return 0.5 * (acc.ao.x + acc.ao.y) / (1.0 - HBAO_SIN_BIAS); }

// Lines combine as the mean of their OCC (the star's mean over its directions).
vec2 est_line_sums(Acc acc) { return vec2(est_occlusion(acc), 1.0); }
