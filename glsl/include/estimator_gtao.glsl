// estimator_gtao.glsl — ground-truth-based AO [JWPJ16]: cosine-weighted visibility, integrated in
// closed form between two horizons per slice (Jimenez, Wu, Pesce, Jarabo, "Practical Real-Time
// Strategies for Accurate Indirect Occlusion", 2016).
//
// A line through p in screen direction e is one slice: the points projecting onto it lie in the
// plane S through the camera that holds P's view vector V = -P/|P| and e. In S, directions are
// angles θ from V, positive towards t (e's view-space direction made orthogonal to V). P's normal
// projects onto S as n_p = n - a (a·n), a = t × V, of length |n_p| and at angle γ from V:
//     cos γ = n_p·V / |n_p|,   sin γ = n_p·t / |n_p|.
// Each side of the line has a horizon: the highest elevation ε of its taps above the tangent
// line of S (the tangent plane seen in the slice), sin ε_t = (Q_t - P)·n / (|Q_t - P| |n_p|)
// (for a tap in S, (Q - P)·n = (Q - P)·n_p), no lower than the tangent itself (ε ≥ 0). So side 0
// (taps at +t) has its horizon at h0 = γ + π/2 - ε0 and side 1 at h1 = γ - π/2 + ε1, and the
// slice's visibility is the paper's Eq. (10),
//     â = (|n_p| / 4) Σ_{h ∈ {h0, h1}} (-cos(2h - γ) + cos γ + 2 h sin γ)
//       = (|n_p| / 4) (cos(γ - 2ε0) + cos(γ + 2ε1) + 2 cos γ + (4γ - 2ε0 + 2ε1) sin γ),
// written with the horizons' sines and cosines, so that only γ, ε0 and ε1 need an inverse
// (`gtao_asin`, a polynomial the CPU twin computes alike). With both horizons on the tangent
// line, â_open = |n_p| (cos γ + γ sin γ); averaged over slice directions, â is the cosine-
// weighted visibility. A line's OCC is its occluded share, 1 - â / â_open: one line over an open
// plane reads exactly unoccluded at every view angle, whatever the pixel rounding of its taps
// (they all have (Q - P)·n = 0). Lines combine as Σ (â_open - â) / Σ â_open (est_line_sums),
// which the full form's star of k slices takes to the integral itself as k grows.
//
// Falloff: the truths cut rays at R. A tap counts fully up to 0.95 R and not at all beyond R,
// its elevation blended towards the tangent in between (a continuous step, so that the GPU and
// the CPU twin cannot fall on two sides of a hard cut).
//
// What the separable forms transport for GTAO: a neighbour's x line is another slice only if it
// passes through P; so, as for HBAO, the transport (ao_transport.comp) counts the two adjacent
// neighbours' lines, one step away, as two more slices of p's star, each carrying its own
// occluded share (OCC), weighted by similarity. Nothing else of a neighbour's slice is p's.

// Shape (build.rs's TECHNIQUES): P is the slice's apex, not a tap; the full form is a star of
// k slices; no weighted sums.
const float GTAO_HALF_PI = 1.57079632679;

struct Acc {
    float inv_projected;   // 1 / |n_p| (0 where the slice holds no part of the normal)
    float projected;       // |n_p|
    float cos_gamma;
    float sin_gamma;
    vec2  sin_horizon;     // per side, sin ε of the highest tap so far (0: the tangent)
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
    float r = GTAO_HALF_PI - sqrt(1.0 - a) * p;
    return x < 0.0 ? -r : r;
}

Acc est_begin(Surface c, ivec2 e) {
    vec3 view = normalize(-c.pos);
    // e is in screen pixels with y down: its view-space direction is (e.x, -e.y, 0)
    vec3 d = vec3(float(e.x), -float(e.y), 0.0);
    vec3 t = d - view * dot(d, view);
    float t_len = length(t);
    t = t_len > 0.0 ? t / t_len : vec3(1.0, 0.0, 0.0);
    vec3 a = cross(t, view);
    vec3 n_p = c.normal - a * dot(c.normal, a);
    Acc acc;
    acc.projected = length(n_p);
    acc.inv_projected = acc.projected > 0.0 ? 1.0 / acc.projected : 0.0;
    acc.cos_gamma = dot(n_p, view) * acc.inv_projected;
    acc.sin_gamma = dot(n_p, t) * acc.inv_projected;
    acc.sin_horizon = vec2(0.0);
    return acc;
}

void est_tap(inout Acc acc, Surface c, ivec2 q, Surface tap, int side) {
    vec3 v = tap.pos - c.pos;
    float d = length(v);
    float sin_e = min(dot(v, c.normal) / max(d, 1e-30) * acc.inv_projected, 1.0);
    float falloff = clamp((pc.radius - d) * (1.0 / (0.05 * pc.radius)), 0.0, 1.0);
    // selects, not early returns (see estimator_hbao.glsl): background and P itself raise nothing
    bool counts = !is_background(tap) && d > 0.0;
    acc.sin_horizon[side] = counts ? max(acc.sin_horizon[side], sin_e * falloff) : acc.sin_horizon[side];
}

vec2 est_line_sums(Acc acc) {
    float cg = acc.cos_gamma;
    float sg = acc.sin_gamma;
    float gamma = gtao_asin(sg);
    vec2 s = acc.sin_horizon;
    vec2 c = sqrt(max(1.0 - s * s, 0.0));
    vec2 eps = vec2(gtao_asin(s.x), gtao_asin(s.y));
    // cos(γ - 2ε0) and cos(γ + 2ε1), from cos 2ε = 1 - 2 sin²ε and sin 2ε = 2 sin ε cos ε
    float arc0 = cg * (1.0 - 2.0 * s.x * s.x) + sg * (2.0 * s.x * c.x);
    float arc1 = cg * (1.0 - 2.0 * s.y * s.y) - sg * (2.0 * s.y * c.y);
    float visible = acc.projected * 0.25 * (arc0 + arc1 + 2.0 * cg + (4.0 * gamma - 2.0 * eps.x + 2.0 * eps.y) * sg);
    float open = acc.projected * (cg + gamma * sg);
    return vec2(max(open - visible, 0.0), open);
}

float est_occlusion(Acc acc) {
    vec2 s = est_line_sums(acc);
    return s.y > 0.0 ? clamp(s.x / s.y, 0.0, 1.0) : 0.0;
}
