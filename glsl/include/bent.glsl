// bent.glsl — the bent normal beside the AO, for the estimators that give one per line
// (EST_BENT_NORMAL: GTAO, vb), in the kernels specialised with KERNEL_BENT = 1
// (`AoParams::bent_normals`). Without it the kernels skip it (every call is behind a
// KERNEL_BENT test), and no bent image is allocated.
//
// The bent normal is the cosine-weighted mean of the unoccluded directions,
//     B ∝ ∫_open ω (n·ω) dω = (2π/3) n - O,   O = ∫_occluded ω (n·ω) dω,
// the open hemisphere's integral known in closed form and O what the lines estimate. In the
// slices of [JWPJ16] the hemisphere's integral is ∫_0^π dφ of each slice's, so a line's
// estimate of O is π o, with o = b(open) - b(horizons) its occluded directions' sum in the slice
// (est_line_occluded; slice.glsl's closed form of b). Every form takes the mean of its lines'
// o, with the weights its AO gives them, and
//     B = normalize(n - (3/2) mean(o)):
//   full (the star of k slices):   mean over its k lines
//   cross-naive (two slices):      (o_x + o_y) / 2
//   single-axis:                   o_x
//   separable (ao_transport.comp): (o_x(p) + o_y(p) + Σ_{t=±1} w_t o_x(q_t)) / (2 + Σ w_t), the
//       adjacent neighbours' x lines as two more slices of p's star, weighted by similarity as
//       their OCC is (what pass 1 stores for it: its line's o, in BENT_LINE)
//   separable-whole-lines:         the same over every t ≠ 0, with its row weights.
// Why not XeGTAO's sum of the slices' own bent vectors, normalised: an open slice's vector is
// (2/3)(n·V) V + (4/3)(n·t) t, along n only where the slices are spread evenly around V. One
// slice (single-axis) reads V where it crosses n's tilt (40° off n on a plane tilted 40°), and
// the star's screen directions, even on the screen, are uneven around V off the image's centre
// (1.1° off n at 25° off the axis, on a plane facing the camera): src/cpu/mod.rs's open-plane
// test measures both. Here the open part is exact, and an open plane reads n with any lines.
// Stored: B in view space (rgba16f, BENT_RAW); where it vanishes (every direction occluded), n.
// Background pixels store 0. The blur (ao_blur.comp) filters B with the AO's weights and
// normalises again.

#ifndef BENT_GLSL
#define BENT_GLSL

// (an estimator without a bent normal declares nothing of it: the stores are empty)
#if EST_BENT_NORMAL
layout(set = 0, binding = BINDING_BENT_RAW, rgba16f) uniform writeonly image2D u_bent_raw;
#endif

// B from the lines' mean occluded vector
vec3 bent_direction(vec3 mean_occluded, vec3 normal) {
    vec3 b = normal - 1.5 * mean_occluded;
    float len = length(b);
    return len > 1e-20 ? b / len : normal;
}

void store_bent(ivec2 p, vec3 mean_occluded, vec3 normal) {
#if EST_BENT_NORMAL
    if (KERNEL_BENT != 0) imageStore(u_bent_raw, p, vec4(bent_direction(mean_occluded, normal), 0.0));
#endif
}

void store_no_bent(ivec2 p) {
#if EST_BENT_NORMAL
    if (KERNEL_BENT != 0) imageStore(u_bent_raw, p, vec4(0.0));
#endif
}

#endif
