// estimator_crytek.glsl — Crytek SSAO [Mit07], normal-oriented, with a linear depth comparison.
//
// Each tap stands for one sample point S in the hemisphere: the middle of its column's chord,
// λ_S = (λ_enter + λ_exit) / 2 (the per-pixel randomised frames supply the jitter). The depth
// buffer occludes S when its surface Q at the tap lies in front of S (Mittring's comparison,
// made linear over a band of ε R so that it is continuous):
//     occ_t = clamp((λ_S - z_q) / (ε R), 0, 1) · range_weight(|Q - P|)
// Each sample is weighted by the volume it stands for, its chord length ℓ_t = λ_exit - λ_enter:
//     num_t = ℓ_t occ_t,  den_t = ℓ_t,   OCC = Σ w_t num_t / Σ w_t den_t,   AO = 1 - OCC
// (paper Eq. (1) over the k×k taps with w_t = 1; the polar cross weighs its taps by |t|).
#include "hemisphere_chord.glsl"

// Shape (build.rs's TECHNIQUES): the centre pixel is a tap (a k-tap line), the full form a
// k×k grid, OCC a ratio of weighted sums.
const float CRYTEK_EPSILON = 0.1;     // width of the linear comparison, as a fraction of R

struct Acc { vec2 sums; };            // (Σ w num, Σ w den)

Acc est_begin(Surface c, ivec2 e) { return Acc(vec2(0.0)); }

vec2 est_tap_sums(Surface c, ivec2 q, Surface tap) {
    vec2 chord = hemisphere_chord(c, view_ray(q));
    float len = chord.y - chord.x;
    bool in_hemisphere = len > 0.0;
    float sample_depth = 0.5 * (chord.x + chord.y);
    float in_front = clamp((sample_depth - tap.depth) * (1.0 / (CRYTEK_EPSILON * pc.radius)), 0.0, 1.0);
    float occluded = len * in_front * range_weight(distance(tap.pos, c.pos));
    // selects, not early returns (see estimator_hbao.glsl); a background column is empty
    return vec2((in_hemisphere && !is_background(tap)) ? occluded : 0.0, in_hemisphere ? len : 0.0);
}

void est_tap(inout Acc acc, Surface c, ivec2 q, Surface tap, int side) { acc.sums += est_tap_sums(c, q, tap); }

float est_occlusion(Acc acc) { return acc.sums.y > 0.0 ? acc.sums.x / acc.sums.y : 0.0; }
