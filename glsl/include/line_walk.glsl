// line_walk.glsl — one 1D evaluation of the estimator along a screen line through p, shared
// by the separable passes and the full form's star layout.
//
// The taps are q_t = p + t · s · e for t = -h … h (t = 0 only when EST_CENTER_TAP), visited
// outwards (t = 1, -1, 2, -2, …) so that horizon-based estimators see each half-line in order.
//
// `polar` (weighted-sum estimators only) weighs tap t by its distance |t| from P, the polar
// area element r dr dθ: with the line's direction drawn uniformly (the interleaved frames),
// a line through P samples the disc with density ∝ 1/r, and the weight |t| makes the line an
// unbiased sample of the disc's area, as the full form's grid is. The centre (r = 0) then
// weighs nothing and is skipped.
//
// The including kernel defines `void on_tap(ivec2 q, Surface tap, int t, vec2 tap_sums)`
// before this file: it is called once per fetched tap (with the tap's unweighted (num, den)
// for a weighted-sum estimator, vec2(0) otherwise), which lets pass 2 reuse each fetch for its
// transport.

#ifndef LINE_WALK_GLSL
#define LINE_WALK_GLSL

// Adds tap t (at pixel q, surface s) to acc, then calls the hook.
void walk_tap(inout Acc acc, Surface c, ivec2 q, Surface s, int t, int side, bool polar) {
#if EST_WEIGHTED_SUMS
    vec2 tap_sums = est_tap_sums(c, q, s);
    acc.sums += (polar ? float(abs(t)) : 1.0) * tap_sums;
    on_tap(q, s, t, tap_sums);
#else
    est_tap(acc, c, q, s, side);
    on_tap(q, s, t, vec2(0.0));
#endif
}

Acc walk_line(ivec2 p, Surface c, ivec2 e, int s4, int h, bool polar) {
    Acc acc = est_begin(c, e);
    if (EST_CENTER_TAP != 0 && !polar) walk_tap(acc, c, p, c, 0, 0, polar);
    // h is a specialisation constant, so the walk unrolls into straight-line code: the tap
    // offsets and weights become constants (docs/shaders.md)
    [[unroll]] for (int t = 1; t <= h; ++t) {
        int level = mip_level(t * s4);   // 0 without a depth MIP (ao_common.glsl)
        ivec2 q_pos = mip_snap(line_tap(p, s4, e, t), level);
        walk_tap(acc, c, q_pos, fetch_tap(q_pos, level), t, 0, polar);
        ivec2 q_neg = mip_snap(line_tap(p, s4, e, -t), level);
        walk_tap(acc, c, q_neg, fetch_tap(q_neg, level), -t, 1, polar);
    }
    return acc;
}

#endif
