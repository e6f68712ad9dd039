// estimator.glsl — picks the technique's estimator at build time (build.rs defines one of
// ESTIMATOR_CRYTEK, ESTIMATOR_VO, ESTIMATOR_HBAO, ESTIMATOR_GTAO, ESTIMATOR_VB per compiled kernel).
//
// The estimator's shape comes with it, as defines of 0 or 1 that build.rs writes from its
// TECHNIQUES table (the same table gives Rust's `Technique::kind()`, which the CPU twin reads):
//     EST_CENTER_TAP     is the centre pixel a tap of a line (Crytek, VO) or not (HBAO, GTAO)
//     EST_STAR_LAYOUT    full form: a star of k lines through P (HBAO, GTAO) or a k×k grid
//     EST_WEIGHTED_SUMS  1: a weighted-sum estimator (Crytek, VO), 0: a horizon one (HBAO, GTAO)
// An estimator is otherwise the only thing a technique provides. Its interface:
//     struct Acc;                  what one line (or the whole grid) accumulates
//     Acc   est_begin(Surface centre, ivec2 e);   e: the line's screen direction (1/4096 units;
//              the grid passes its ex); an estimator that needs the line's plane (GTAO's slice)
//              sets it up here
//     void  est_tap(inout Acc, Surface centre, ivec2 tap_pixel, Surface tap, int side);
//              side = 0 for taps at +t (and the centre), 1 for taps at -t; along a half-line the
//              taps arrive in increasing |t|
//     float est_occlusion(Acc);    OCC ∈ [0, 1] of what was accumulated
// A weighted-sum estimator's OCC is a ratio of sums over its taps,
//     OCC = Σ w_t num_t / Σ w_t den_t,
// so its taps can carry quadrature weights w_t (the polar cross) and the sums of several lines
// can be added before the ratio is taken (the way the full form sums its grid). It also has:
//     vec2  est_tap_sums(Surface centre, ivec2 tap_pixel, Surface tap);   (num_t, den_t)
//     Acc is struct { vec2 sums; }: (Σ w num, Σ w den); est_tap adds a tap with w = 1
// A horizon estimator's line is not a sum over its taps (the horizon is a running maximum), so
// neither applies to it. It says instead how its lines combine (the full form's star):
//     vec2  est_line_sums(Acc);    (numerator, weight): lines combine as Σ num / Σ weight
// Adding a technique: write estimator_<name>.glsl with this interface, add a branch here, give
// its shape in build.rs's TECHNIQUES, and register it in src/ao/technique.rs (docs/shaders.md lists every place).
#if defined(ESTIMATOR_CRYTEK)
#include "estimator_crytek.glsl"
#elif defined(ESTIMATOR_VO)
#include "estimator_vo.glsl"
#elif defined(ESTIMATOR_HBAO)
#include "estimator_hbao.glsl"
#elif defined(ESTIMATOR_GTAO)
#include "estimator_gtao.glsl"
#elif defined(ESTIMATOR_VB)
#include "estimator_vb.glsl"
#elif defined(ESTIMATOR_FLOOR)
// The benchmark's floor twin of a technique (build.rs builds each kernel with it too, with the
// technique's shape defines): the same taps, none of the estimator's maths.
#include "estimator_floor.glsl"
#else
#error "define one of ESTIMATOR_CRYTEK, ESTIMATOR_VO, ESTIMATOR_HBAO, ESTIMATOR_GTAO, ESTIMATOR_VB (or ESTIMATOR_FLOOR)"
#endif
