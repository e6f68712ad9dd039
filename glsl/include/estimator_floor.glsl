// estimator_floor.glsl — the floor twin of a technique's estimator (benchmark only: `table1
// --floors`, docs/shaders.md). Compiled with ESTIMATOR_FLOOR and the technique's shape defines
// (EST_CENTER_TAP, EST_STAR_LAYOUT, EST_WEIGHTED_SUMS), it keeps the technique's layout — a
// centre tap or not, a grid or a star, weighted sums or a horizon — so the
// kernel fetches the same taps at the same positions, and replaces the
// estimator's arithmetic by the least that keeps every fetch alive: each tap adds its depth and
// its normal's x to two sums,
//     (num_t, den_t) = (z_q, 1 + n_q.x),   OCC = s / (1 + s),  s = 10^-3 (Σ num + Σ den)
// (the value means nothing; it is finite, in [0, 1), and the same on the CPU twin, `Floor` in
// src/cpu/estimators.rs, which is how the tests know the taps are the same). A pass's
// time over its floor's is then what its arithmetic costs on top of its memory traffic.

struct Acc { vec2 sums; };

Acc est_begin(Surface c, ivec2 e) { return Acc(vec2(0.0)); }

vec2 est_tap_sums(Surface c, ivec2 q, Surface tap) { return vec2(tap.depth, 1.0 + tap.normal.x); }

void est_tap(inout Acc acc, Surface c, ivec2 q, Surface tap, int side) { acc.sums += est_tap_sums(c, q, tap); }

float est_occlusion(Acc acc) {
    float s = 1e-3 * (acc.sums.x + acc.sums.y);
    return s / (1.0 + s);
}

vec2 est_line_sums(Acc acc) { return vec2(est_occlusion(acc), 1.0); }

// A technique with a bent normal (EST_BENT_NORMAL): the least that keeps the kernels' bent
// stores alive, none of its maths.
vec3 est_line_occluded(Acc acc) { return vec3(0.0, 0.0, 1e-3 * acc.sums.x); }

// The transport's geometric weight, as the floor computes it: the neighbour's fetch kept, its
// maths dropped. The kernels call it after including this file, so the name is redirected here
// and ao_common.glsl's reference weight stays as a reader copies it.
float floor_geometric_weight(Surface c, Surface q) { return q.depth; }
#define geometric_weight floor_geometric_weight
