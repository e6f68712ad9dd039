// line_walk.glsl — one 1D evaluation of the estimator along a screen line through p, shared
// by the separable passes and the full form's star layout.
//
// The taps are q_t = p + t · s · e for t = -h … h (t = 0 only when EST_CENTER_TAP), visited
// outwards (t = 1, -1, 2, -2, …) so that horizon-based estimators see each half-line in order.
// The including kernel defines `void on_tap(ivec2 q, Surface tap, int t)` before this file: it
// is called once per fetched tap, which lets pass 2 reuse each fetch for its transport.

#ifndef LINE_WALK_GLSL
#define LINE_WALK_GLSL

Acc walk_line(ivec2 p, Surface c, ivec2 e, int s4, int h) {
    Acc acc = est_begin();
    if (EST_CENTER_TAP) {
        est_tap(acc, c, p, c, 0);
        on_tap(p, c, 0);
    }
    // h is a specialisation constant, so the walk unrolls into straight-line code: the tap
    // offsets and transport row weights become constants (on lavapipe, -26 % for HBAO's full
    // form and -9 % for its separable pair at k = 21; the same code serves both)
    [[unroll]] for (int t = 1; t <= h; ++t) {
        ivec2 q_pos = line_tap(p, s4, e, t);
        Surface s_pos = fetch_surface(q_pos);
        est_tap(acc, c, q_pos, s_pos, 0);
        on_tap(q_pos, s_pos, t);

        ivec2 q_neg = line_tap(p, s4, e, -t);
        Surface s_neg = fetch_surface(q_neg);
        est_tap(acc, c, q_neg, s_neg, 1);
        on_tap(q_neg, s_neg, -t);
    }
    return acc;
}

#endif
