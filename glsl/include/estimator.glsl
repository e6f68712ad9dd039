// estimator.glsl — picks the technique's estimator at build time (build.rs defines one of
// ESTIMATOR_CRYTEK, ESTIMATOR_VO, ESTIMATOR_HBAO per compiled kernel).
//
// An estimator is the only thing a technique provides. Its interface:
//     const bool EST_CENTER_TAP;   is the centre pixel a tap of a line (Crytek, VO) or not (HBAO)
//     const bool EST_STAR_LAYOUT;  full form: a star of k lines through P (HBAO) or a k×k grid
//     struct Acc;                  what one line (or the whole grid) accumulates
//     Acc   est_begin();
//     void  est_tap(inout Acc, Surface centre, ivec2 tap_pixel, Surface tap, int side);
//              side = 0 for taps at +t (and the centre), 1 for taps at -t; along a half-line the
//              taps arrive in increasing |t|
//     float est_occlusion(Acc);    OCC ∈ [0, 1] of what was accumulated
// Adding a technique: write estimator_<name>.glsl with this interface, add a branch here, and
// add its name to TECHNIQUES in build.rs and to src/technique.rs (and its CPU twin).
#if defined(ESTIMATOR_CRYTEK)
#include "estimator_crytek.glsl"
#elif defined(ESTIMATOR_VO)
#include "estimator_vo.glsl"
#elif defined(ESTIMATOR_HBAO)
#include "estimator_hbao.glsl"
#else
#error "define one of ESTIMATOR_CRYTEK, ESTIMATOR_VO, ESTIMATOR_HBAO"
#endif
