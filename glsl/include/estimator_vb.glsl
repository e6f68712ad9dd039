// estimator_vb.glsl — visibility-bitmask AO [TLG23] with GTAO's cosine weights ("GT-VBAO"):
// Therrien, Levesque, Gilet, "Screen Space Indirect Lighting with Visibility Bitmasks", 2023.
//
// GTAO (estimator_gtao.glsl) keeps one horizon a side and assumes everything below it is solid:
// a height field, so a thin pole darkens the wall behind it as a wall would. Here each tap is a
// slab of thickness T: its front face Q and its back face Q - T V (moved away from the camera
// along P's view ray V, which lies in the slice, so the back stays in it), and light passes
// behind the slab. The slice's hemisphere (the half-circle above the tangent line, from side 0's
// tangent to side 1's) is cut into N = 32 sectors, one bit each; a tap sets the bits of the
// directions between its front and its back; the slice's visibility is what the unset bits
// leave.
//
// The sectors are equal shares of GTAO's cosine-weighted integral, not equal angles: sector i
// covers u ∈ [i/32, (i+1)/32] of the slice's open visibility, where a direction at angle θ from
// V has
//     u(θ) = (K(θ_0) - K(θ)) / (K(θ_0) - K(θ_1)),   K(θ) = ∫_0^θ cos(φ - γ) |sin φ| dφ
// (θ_0 = γ + π/2 and θ_1 = γ - π/2 the two tangents), the projected-normal integral of
// [JWPJ16] Eq. (10) up to θ: K(θ) = sgn(θ) (F(θ) - F(0)), F(θ) = -cos(2θ - γ)/4 + θ sin γ / 2.
// So each bit weighs â_open / 32, and the slice's visibility is
//     â = â_open (1 - popcount(mask) / 32).
// With T → ∞ every back face is below the tangent, each tap's interval reaches the tangent of its
// side, the union of a side's intervals is GTAO's occluded arc from its horizon down, and the
// estimator is GTAO up to the sectors' rounding (below). A tap's ends are measured as GTAO
// measures its horizon, as elevations above the tangent of the tap's side with
// sin ε = (X - P)·n / (|X - P| |n_p|), so that limit is GTAO's own. It shares GTAO's fold: a tap
// past the normal's zenith counts as its mirror image below it, and its slab reaches down from
// there (a back face is never taken above its front), so a thicker slab covers at least what a
// thinner one does. cos(2θ - γ) comes from sin ε and cos ε by double angles; θ itself (for
// θ sin γ) is the one inverse a tap end needs (`gtao_asin`, the polynomial GTAO uses; no acos).
//
// Rounding: a sector is set when the direction through its middle lies in a tap's interval: the
// interval's ends u_lo ≤ u_hi become sector boundaries by rounding to the nearest,
// bits [⌊32 u_lo + 1/2⌋, ⌊32 u_hi + 1/2⌋). Rounding to the nearest moves each end by at most half
// a sector and neither darkens nor lightens on average; the paper's rule (floor the start, ceil
// the width) never loses an interval thinner than a sector but widens every interval by half a
// sector on average, which against GTAO (T → ∞) is a bias of up to 1/32 a side. With the rule
// here, at T → ∞, a side's horizon moves the slice's occluded share by at most 1/64, so a star
// of slices is GTAO's within 1/32 (tests/bitmask.rs measures it).
//
// Bridges: the taps sample a surface every R/h, and a slab thinner than that spacing leaves the
// directions between two neighbouring taps of one wall uncovered, so light leaks through walls
// between the taps. Two neighbouring taps of a side whose slabs overlap in depth (their distances
// along -V within T) are taken as one object, and the directions between them are covered too:
// the tap marks the hull of its own interval and the previous tap's (the quadrilateral of their
// fronts and backs, seen from P). A gap deeper than T between them (a pole before a wall) is not
// bridged. It brings vb closer to both truths on every scene measured, most where T is thin
// against the taps' spacing (docs/findings.md, "Visibility bitmask AO"). At T → ∞ every interval
// reaches the tangent already, so the bridges change nothing there, and a thicker slab still
// covers at least what a thinner one does.
//
// Falloff: as GTAO's, a tap counts fully up to 0.95 R and not at all beyond R, both its ends'
// elevations blended towards the tangent in between; a tap in the blend neither bridges nor is
// bridged to (its faded interval would bridge down to the tangent).
//
// Lines combine as GTAO's: the star as Σ (â_open - â) / Σ â_open, a line's OCC as
// (â_open - â) / D(P) (slice.glsl). What the separable form transports: the two adjacent
// neighbours' lines' OCC, as for GTAO (ao_transport.comp): a neighbour's mask is of another
// slice, at another apex, and its sectors do not map onto P's.

// Shape (build.rs's TECHNIQUES): GTAO's, a star of slices through P, no weighted sums.
#include "slice.glsl"

const int VB_SECTORS = 32;

struct Acc {
    Slice slice;
    float mean_open;     // D(P) (slice.glsl); the star does not read it
    float k_top;         // K(θ_0), side 0's tangent
    float inv_k_open;    // 1 / (K(θ_0) - K(θ_1))
    uint  occupied;      // bit i: sector i is behind some tap's slab
    vec3  prev[2];       // per side, the previous tap's own (u_lo, u_hi) and its distance along -V
                         // (the bridge); a negative distance: none
};

const vec3 VB_NO_PREVIOUS = vec3(0.0, 0.0, -1.0);

// K(θ) (see the header) at the direction of elevation ε above the tangent of `side`
// (sin ε = s ∈ [0, 1]): θ = γ + π/2 - ε on side 0, γ - π/2 + ε on side 1.
float vb_cumulative(Slice sl, float s, int side) {
    float sigma = side == 0 ? 1.0 : -1.0;
    float c = sqrt(max(1.0 - s * s, 0.0));
    float theta = sl.gamma + sigma * (SLICE_HALF_PI - gtao_asin(s));
    // -cos(2θ - γ) = cos(γ - 2σε) = cos γ cos 2ε + σ sin γ sin 2ε, by double angles
    float f = 0.25 * (sl.cos_gamma * (1.0 - 2.0 * s * s) + sigma * sl.sin_gamma * (2.0 * s * c)) + 0.5 * theta * sl.sin_gamma;
    float f0 = -0.25 * sl.cos_gamma;   // F(0)
    return theta >= 0.0 ? f - f0 : f0 - f;
}

// The share u ∈ [0, 1] of the slice's open visibility between side 0's tangent and that direction.
float vb_share(Acc acc, float s, int side) { return (acc.k_top - vb_cumulative(acc.slice, s, side)) * acc.inv_k_open; }

// The bits below sector n (n ∈ [0, 32]).
uint vb_bits_below(int n) { return n >= VB_SECTORS ? 0xFFFFFFFFu : (1u << uint(max(n, 0))) - 1u; }

Acc est_begin(Surface c, ivec2 e) {
    Acc acc;
    acc.slice = slice_begin(c, e);
    acc.mean_open = slice_mean_open(c, acc.slice.view);
    acc.k_top = vb_cumulative(acc.slice, 0.0, 0);
    float k_open = acc.k_top - vb_cumulative(acc.slice, 0.0, 1);
    acc.inv_k_open = k_open > 0.0 ? 1.0 / k_open : 0.0;
    acc.occupied = 0u;
    acc.prev[0] = VB_NO_PREVIOUS;
    acc.prev[1] = VB_NO_PREVIOUS;
    return acc;
}

void est_tap(inout Acc acc, Surface c, ivec2 q, Surface tap, int side) {
    vec3 front = tap.pos - c.pos;
    vec3 back = front - pc.thickness * acc.slice.view;
    float d = length(front);
    float falloff = clamp((pc.radius - d) * (1.0 / (0.05 * pc.radius)), 0.0, 1.0);
    // sin ε of both faces, as GTAO's horizon, blended towards the tangent by the falloff
    float s_front = clamp(dot(front, c.normal) / max(d, 1e-30) * acc.slice.inv_projected, 0.0, 1.0) * falloff;
    // the slab reaches from its front down to its back, never above the front: a front past the
    // normal's zenith is folded below it (as GTAO's horizon is), and its back, crossing the
    // zenith, would otherwise rise above the fold
    float s_back = min(clamp(dot(back, c.normal) / max(length(back), 1e-30) * acc.slice.inv_projected, 0.0, 1.0) * falloff, s_front);
    float u_front = vb_share(acc, s_front, side);
    float u_back = vb_share(acc, s_back, side);
    vec2 own = vec2(min(u_front, u_back), max(u_front, u_back));
    // selects, not early returns (see estimator_hbao.glsl): background and P itself mark nothing
    bool counts = !is_background(tap) && d > 0.0;
    // the bridge (see the header): to the previous tap of this side, where both count fully and
    // their slabs overlap in depth, the directions between them are covered too
    float along = -dot(tap.pos, acc.slice.view);
    vec3 prev = acc.prev[side];
    bool whole = counts && falloff >= 1.0;
    bool bridged = whole && prev.z >= 0.0 && abs(along - prev.z) <= pc.thickness;
    vec2 u = bridged ? vec2(min(own.x, prev.x), max(own.y, prev.y)) : own;
    acc.prev[side] = whole ? vec3(own, along) : VB_NO_PREVIOUS;
    int lo = int(floor(float(VB_SECTORS) * u.x + 0.5));
    int hi = int(floor(float(VB_SECTORS) * u.y + 0.5));
    uint bits = vb_bits_below(hi) & ~vb_bits_below(lo);
    acc.occupied |= counts ? bits : 0u;
}

// (occluded, open) visibility: â_open - â = â_open · popcount / 32
vec2 est_line_sums(Acc acc) {
    float open = slice_open(acc.slice);
    return vec2(open * float(bitCount(acc.occupied)) * (1.0 / float(VB_SECTORS)), open);
}

float est_occlusion(Acc acc) { return slice_occlusion(est_line_sums(acc), acc.mean_open); }

// The bent normal (bent.glsl) wants the line's occluded directions, o = |n_p| ∫ ω dK over the
// set sectors (ω(θ) = V cos θ + t sin θ, dK = cos(θ - γ) |sin θ| dθ, the sectors' own measure).
// Over a run of set sectors [a, b) that is |n_p| (Φ(θ_a) - Φ(θ_b)), θ_i the direction at share
// u = i/32, and
//     Φ(θ) = ∫_0^θ ω dK = sgn θ (V Iv(θ) + t It(θ)),
//     Iv(θ) = (cos γ (1 - cos³θ) + sin γ sin³θ) / 3,   It(θ) = (cos γ sin³θ + sin γ (2 - 3 cos θ + cos³θ)) / 3
// (slice.glsl's integrals, here with |sin θ|, as K has it). θ_i is found on its side by bisection
// of vb_share over the elevation's sine s (16 halvings: s within 2^-16; no trigonometry), and
// sin θ, cos θ follow from s: θ = γ + σ(π/2 - ε), so cos θ = cos γ s - σ sin γ c,
// sin θ = sin γ s + σ cos γ c (c = cos ε). An open slice sets no sector: o = 0.
const int VB_BISECTIONS = 16;

// Φ(θ) at the direction of elevation sin ε = s above the tangent of side σ.
vec3 vb_direction_integral(Slice sl, float s, float sigma) {
    float c = sqrt(max(1.0 - s * s, 0.0));
    float cos_t = sl.cos_gamma * s - sigma * sl.sin_gamma * c;
    float sin_t = sl.sin_gamma * s + sigma * sl.cos_gamma * c;
    float sin3 = sin_t * sin_t * sin_t;
    float cos3 = cos_t * cos_t * cos_t;
    float iv = (sl.cos_gamma * (1.0 - cos3) + sl.sin_gamma * sin3) * (1.0 / 3.0);
    float it = (sl.cos_gamma * sin3 + sl.sin_gamma * (2.0 - 3.0 * cos_t + cos3)) * (1.0 / 3.0);
    return (sin_t < 0.0 ? -1.0 : 1.0) * (sl.view * iv + it * sl.tangent);
}

// Φ at the boundary of sector i (i ∈ [0, 32]): the share u = i/32, on side 0 up to the normal's
// zenith (s = 1), where vb_share rises with s, on side 1 beyond it, where it falls with s.
vec3 vb_boundary_integral(Acc acc, int i) {
    float u = float(i) * (1.0 / float(VB_SECTORS));
    int side = u <= vb_share(acc, 1.0, 0) ? 0 : 1;
    float lo = 0.0;
    float hi = 1.0;
    [[unroll]] for (int k = 0; k < VB_BISECTIONS; ++k) {
        float mid = 0.5 * (lo + hi);
        // below u (side 0) or beyond it (side 1): the boundary lies higher
        bool higher = side == 0 ? vb_share(acc, mid, 0) < u : vb_share(acc, mid, 1) > u;
        lo = higher ? mid : lo;
        hi = higher ? hi : mid;
    }
    float s = i == 0 || i == VB_SECTORS ? 0.0 : 0.5 * (lo + hi);
    return vb_direction_integral(acc.slice, s, side == 0 ? 1.0 : -1.0);
}

vec3 est_line_occluded(Acc acc) {
    vec3 o = vec3(0.0);
    uint m = acc.occupied;
    // one run of set sectors [a, b) a turn; at most 16 runs in 32 bits
    for (int run = 0; run < VB_SECTORS / 2 && m != 0u; ++run) {
        int a = findLSB(m);
        uint unset_above = ~m & ~vb_bits_below(a);
        int b = unset_above == 0u ? VB_SECTORS : findLSB(unset_above);
        o += vb_boundary_integral(acc, a) - vb_boundary_integral(acc, b);
        m &= ~vb_bits_below(b);
    }
    return acc.slice.projected * o;
}
