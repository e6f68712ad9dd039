// estimator_vo.glsl — volumetric obscurance [LS10], over the normal-oriented hemisphere.
//
// Each tap integrates its whole column instead of one point on it (line sampling): the depth
// buffer treats the space behind the visible surface as solid, so the occupied part of the
// chord [λ_enter, λ_exit] is the part behind z_q:
//     o_t = max(0, λ_exit - max(λ_enter, z_q)) · range_weight(|Q - P|)
//     OCC = Σ o_t / Σ ℓ_t   (the occupied fraction of the hemisphere's volume),   AO = 1 - OCC
// Restricting the sphere of [LS10] to the hemisphere above the tangent plane is its
// normalisation: an open plane occupies exactly none of it, at every view angle.
#include "hemisphere_chord.glsl"

const bool EST_CENTER_TAP = true;
const bool EST_STAR_LAYOUT = false;

struct Acc { float num; float den; };

Acc est_begin() { return Acc(0.0, 0.0); }

void est_tap(inout Acc acc, Surface c, ivec2 q, Surface tap, int side) {
    vec2 chord = hemisphere_chord(c, view_ray(q));
    float len = chord.y - chord.x;
    bool in_hemisphere = len > 0.0;
    float occupied = max(0.0, chord.y - max(chord.x, tap.depth)) * range_weight(distance(tap.pos, c.pos));
    // selects, not early returns (see estimator_hbao.glsl); a background column is empty
    acc.den += in_hemisphere ? len : 0.0;
    acc.num += (in_hemisphere && !is_background(tap)) ? occupied : 0.0;
}

float est_occlusion(Acc acc) { return acc.den > 0.0 ? acc.num / acc.den : 0.0; }
