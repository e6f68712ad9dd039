// estimator_vo.glsl — volumetric obscurance [LS10], over the normal-oriented hemisphere.
//
// Each tap integrates its whole column instead of one point on it (line sampling): the depth
// buffer treats the space behind the visible surface as solid, so the occupied part of the
// chord [λ_enter, λ_exit] is the part behind z_q:
//     num_t = max(0, λ_exit - max(λ_enter, z_q)) · range_weight(|Q - P|),  den_t = λ_exit - λ_enter
//     OCC = Σ w_t num_t / Σ w_t den_t   (the occupied fraction of the hemisphere's volume)
// Restricting the sphere of [LS10] to the hemisphere above the tangent plane is its
// normalisation: an open plane occupies exactly none of it, at every view angle.
#include "hemisphere_chord.glsl"

// Shape (build.rs's TECHNIQUES): a centre tap, a k×k grid, weighted sums.

struct Acc { vec2 sums; };            // (Σ w num, Σ w den)

Acc est_begin(Surface c, ivec2 e) { return Acc(vec2(0.0)); }

vec2 est_tap_sums(Surface c, ivec2 q, Surface tap) {
    vec2 chord = hemisphere_chord(c, view_ray(q));
    float len = chord.y - chord.x;
    bool in_hemisphere = len > 0.0;
    float occupied = max(0.0, chord.y - max(chord.x, tap.depth)) * range_weight(distance(tap.pos, c.pos));
    // selects, not early returns (see estimator_hbao.glsl); a background column is empty
    return vec2((in_hemisphere && !is_background(tap)) ? occupied : 0.0, in_hemisphere ? len : 0.0);
}

void est_tap(inout Acc acc, Surface c, ivec2 q, Surface tap, int side) { acc.sums += est_tap_sums(c, q, tap); }

float est_occlusion(Acc acc) { return acc.sums.y > 0.0 ? acc.sums.x / acc.sums.y : 0.0; }
