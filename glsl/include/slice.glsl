// slice.glsl — one slice of GTAO [JWPJ16]: the plane through the camera that holds P's view
// vector and a screen line through p, and what P's normal looks like in it. Shared by the two
// estimators that integrate the cosine-weighted visibility between horizons in a slice
// (estimator_gtao.glsl, estimator_vb.glsl); its CPU twin is `Slice` in src/cpu/estimators.rs.
//
// The points projecting onto a line through p in screen direction e lie in the plane S through
// the camera that holds V = -P/|P| and e. In S, directions are angles θ from V, positive towards
// t (e's view-space direction made orthogonal to V). P's normal projects onto S as
// n_p = n - a (a·n), a = t × V, of length |n_p| and at angle γ from V:
//     cos γ = n_p·V / |n_p|,   sin γ = n_p·t / |n_p|.
// With both horizons on the tangent line (an open slice) the visibility of Eq. (10) is
//     â_open = |n_p| (cos γ + γ sin γ),
// and the mean of â_open over the slice directions is the open hemisphere's visibility.
//
// How one slice stands for all of them (slice_mean_open): a line's occluded share
// 1 - â / â_open is a ratio, and a mean of ratios over frames is not the ratio of the means the
// full form's star takes (Σ (â_open - â) / Σ â_open over k slices): averaged over turned frames,
// the two-line forms stopped at a bias against the star (docs/findings.md, "Accuracy across
// frames"). So a line's OCC divides its occluded visibility by the mean open visibility over
// SLICE_MEAN_DIRS evenly spaced screen directions instead,
//     OCC_line = (â_open - â) / D(P),   D(P) = (1/m) Σ_j â_open(e_j),  e_j at angles jπ/m,
// which is linear in the slice: the mean over frames of the lines' OCC is Σ (â_open - â) /
// Σ â_open over the directions they turned through, the star's own limit. D depends on P alone
// (no taps), and an open plane still reads exactly unoccluded (â = â_open in every slice).

#ifndef SLICE_GLSL
#define SLICE_GLSL

const float SLICE_HALF_PI = 1.57079632679;

struct Slice {
    float projected;       // |n_p|
    float inv_projected;   // 1 / |n_p| (0 where the slice holds no part of the normal)
    float cos_gamma;
    float sin_gamma;
    float gamma;
    vec3  view;            // V
    vec3  tangent;         // t: the slice's direction towards side 0, orthogonal to V
};

// asin(x) for x in [-1, 1]: π/2 - sqrt(1 - |x|) P(|x|), with P the 7th-order polynomial of
// Abramowitz & Stegun 4.4.46 (|error| ≤ 2e-8), sign restored. Written out (not the built-in)
// because Vulkan lets asin/acos/atan be off by thousands of ulps, and the CPU twin must agree.
float gtao_asin(float x) {
    float a = min(abs(x), 1.0);
    float p = -0.0012624911;
    p = p * a + 0.0066700901;
    p = p * a - 0.0170881256;
    p = p * a + 0.0308918810;
    p = p * a - 0.0501743046;
    p = p * a + 0.0889789874;
    p = p * a - 0.2145988016;
    p = p * a + 1.5707963050;
    float r = SLICE_HALF_PI - sqrt(1.0 - a) * p;
    return x < 0.0 ? -r : r;
}

Slice slice_begin(Surface c, ivec2 e) {
    vec3 view = normalize(-c.pos);
    // e is in screen pixels with y down: its view-space direction is (e.x, -e.y, 0)
    vec3 d = vec3(float(e.x), -float(e.y), 0.0);
    vec3 t = d - view * dot(d, view);
    float t_len = length(t);
    t = t_len > 0.0 ? t / t_len : vec3(1.0, 0.0, 0.0);
    vec3 a = cross(t, view);
    vec3 n_p = c.normal - a * dot(c.normal, a);
    Slice s;
    s.projected = length(n_p);
    s.inv_projected = s.projected > 0.0 ? 1.0 / s.projected : 0.0;
    s.cos_gamma = dot(n_p, view) * s.inv_projected;
    s.sin_gamma = dot(n_p, t) * s.inv_projected;
    s.gamma = gtao_asin(s.sin_gamma);
    s.view = view;
    s.tangent = t;
    return s;
}

// â_open of the slice: |n_p| (cos γ + γ sin γ)
float slice_open(Slice s) { return s.projected * (s.cos_gamma + s.gamma * s.sin_gamma); }

// D(P) = (1/m) Σ_j â_open(e_j), e_j = (cos jπ/m, sin jπ/m) on the screen (y down), m = 8. In
// the slice of a view-space direction d, n_p = (n·V) V + (n·t) t, so â_open = n·V + γ (n·t) with
// sin γ = n·t / |n_p|, |n_p|² = (n·V)² + (n·t)²: no cross product needed. At the image's centre
// D is 1; towards a 90° field of view's corners it is not (up to 12 % off), so it is computed.
// Eight directions put it within 4e-5 (relative) of the dense mean for normals up to 60° from
// V, 2.7e-3 at 80° and 9.1e-3 at 88° (the CPU twin's test,
// `the_mean_open_visibility_of_eight_directions_is_the_dense_one`, measures each).
const int SLICE_MEAN_DIRS = 8;
const vec2 SLICE_MEAN_DIR[SLICE_MEAN_DIRS] = vec2[](
    vec2(1.0, 0.0), vec2(0.92387953, 0.38268343), vec2(0.70710678, 0.70710678), vec2(0.38268343, 0.92387953),
    vec2(0.0, 1.0), vec2(-0.38268343, 0.92387953), vec2(-0.70710678, 0.70710678), vec2(-0.92387953, 0.38268343));

float slice_mean_open(Surface c, vec3 view) {
    float nv = dot(c.normal, view);
    float sum = 0.0;
    [[unroll]] for (int j = 0; j < SLICE_MEAN_DIRS; ++j) {
        vec3 d = vec3(SLICE_MEAN_DIR[j].x, -SLICE_MEAN_DIR[j].y, 0.0);
        float dv = dot(d, view);
        float nt = (dot(c.normal, d) - nv * dv) / sqrt(max(1.0 - dv * dv, 1e-30));
        float p = sqrt(nv * nv + nt * nt);
        float gamma = gtao_asin(p > 0.0 ? nt / p : 0.0);
        sum += nv + gamma * nt;
    }
    return sum * (1.0 / float(SLICE_MEAN_DIRS));
}

// A line's OCC from its (occluded, open) visibility (est_line_sums): the occluded visibility
// over D(P), clamped to [0, 1] (a grazing slice's â_open exceeds D by up to π/2).
float slice_occlusion(vec2 line_sums, float mean_open) {
    return mean_open > 0.0 ? clamp(line_sums.x / mean_open, 0.0, 1.0) : 0.0;
}

// The slice's bent normal (XeGTAO's, [JWPJ16] Algorithm 2, here in closed form): the
// cosine-weighted sum of its unoccluded directions, a vector in view space. A direction at angle
// θ from V in the slice is ω(θ) = V cos θ + t sin θ; the 3D integral over the hemisphere in
// slices has the element |sin θ| dθ dφ, and n·ω = |n_p| cos(θ - γ) within the slice, so
//     b = |n_p| ∫_{h1}^{h0} ω(θ) cos(θ - γ) |sin θ| dθ,
// the same integrand as â (Eq. (10)) with ω beside it: b's length is not â, but the sum of b
// over slices points along the star's mean unoccluded direction. Per side σ (+1 for side 0,
// -1 for side 1), with the horizon's elevation ε above the tangent, the arc from V to the
// horizon is a = σγ + π/2 - ε (θ = σa), and
//     b = |n_p| Σ_σ [ V Iv(a_σ, σγ) + σ t It(a_σ, σγ) ],
//     Iv(a, g) = ∫_0^a cos θ cos(θ - g) sin θ dθ = (cos g (1 - cos³a) + sin g sin³a) / 3,
//     It(a, g) = ∫_0^a sin θ cos(θ - g) sin θ dθ = (cos g sin³a + sin g (2 - 3 cos a + cos³a)) / 3,
// each side measured from V as Eq. (10) measures its horizons (so a slice whose side-1 horizon
// rises past V counts as Eq. (10) counts it). sin a and cos a come from γ's and ε's sines and
// cosines: sin a = cos γ cos ε + σ sin γ sin ε, cos a = cos γ sin ε - σ sin γ cos ε; no inverse.
// An open slice facing the camera (γ = 0, ε = 0) gives b = (2/3) V, along its normal.
vec3 slice_bent_side(Slice s, float sin_e, float sigma) {
    float cos_e = sqrt(max(1.0 - sin_e * sin_e, 0.0));
    float sg = sigma * s.sin_gamma;   // sin(σγ)
    float cg = s.cos_gamma;
    float sin_a = cg * cos_e + sg * sin_e;
    float cos_a = cg * sin_e - sg * cos_e;
    float sin3 = sin_a * sin_a * sin_a;
    float cos3 = cos_a * cos_a * cos_a;
    float iv = (cg * (1.0 - cos3) + sg * sin3) * (1.0 / 3.0);
    float it = (cg * sin3 + sg * (2.0 - 3.0 * cos_a + cos3)) * (1.0 / 3.0);
    return s.view * iv + (sigma * it) * s.tangent;
}

// b of a slice whose sides' horizons have elevations with sines sin_e (side 0, side 1).
vec3 slice_bent(Slice s, vec2 sin_e) {
    return s.projected * (slice_bent_side(s, sin_e.x, 1.0) + slice_bent_side(s, sin_e.y, -1.0));
}

#endif
