// estimator_hbao.glsl — horizon-based AO [BSD08].
//
// Along each half-line (side 0: +t, side 1: -t) the taps are visited outwards, t = 1 … h. The
// elevation of tap Q above P's tangent plane is sin h_t = (Q - P)·n / |Q - P| (the tangent angle
// of [BSD08] is folded in by measuring from the tangent plane). Each time the horizon rises, the
// rise is added, attenuated by the falloff W(r) = 1 - r²/R²:
//     AO_dir = Σ_t W(r_t) · (sin h_t - sin h_{t-1}),   sin h_0 = sin(bias)      ([BSD08] Eq. 3)
// A line's occlusion is the mean of its two half-lines, normalised by 1 - sin(bias) so that a
// fully blocked direction reads 1. The full form is a star of k lines through P (k directions
// × (k - 1) taps); the separable form is its two lines ex and ey.

const bool EST_CENTER_TAP = false;    // P itself is the horizon's origin, not a tap
const bool EST_STAR_LAYOUT = true;
const float HBAO_SIN_BIAS = 0.1;      // ignore horizons lower than ~5.7° (tessellation noise)

struct Acc { vec2 sin_horizon; vec2 ao; };

Acc est_begin() { return Acc(vec2(HBAO_SIN_BIAS), vec2(0.0)); }

void est_tap(inout Acc acc, Surface c, ivec2 q, Surface tap, int side) {
    if (is_background(tap)) return;
    vec3 v = tap.pos - c.pos;
    float r2 = dot(v, v);
    if (!(r2 > 0.0)) return;                 // the tap fell on P itself (sub-pixel radius)
    float r2_rel = r2 * (1.0 / (pc.radius * pc.radius));
    if (r2_rel >= 1.0) return;
    float sin_h = dot(v, c.normal) * inversesqrt(r2);
    float rise = sin_h - acc.sin_horizon[side];
    if (rise > 0.0) {
        acc.ao[side] += (1.0 - r2_rel) * rise;
        acc.sin_horizon[side] = sin_h;
    }
}

float est_occlusion(Acc acc) { return 0.5 * (acc.ao.x + acc.ao.y) / (1.0 - HBAO_SIN_BIAS); }
