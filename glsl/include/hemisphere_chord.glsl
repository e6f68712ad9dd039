// hemisphere_chord.glsl — the part of a tap's view ray that lies inside the AO hemisphere.
//
// Crytek and volumetric obscurance both read a tap as a column of space: the view ray through
// the tap pixel, X(λ) = λ · D with λ the linear depth. The column's sample region is its chord
// through the normal-oriented hemisphere of radius R around P:
//     sphere:  |λ D - P|² ≤ R²       ⇒  λ ∈ [(b - √Δ)/a, (b + √Δ)/a],  a = D·D, b = D·P,
//                                        Δ = b² - a (P·P - R²)
//     above the tangent plane:  (λ D - P)·n ≥ 0, linear in λ, so the chord is cut where the
//     height changes sign (an interpolation, never a division by D·n, so grazing views are safe).
// An open plane lies exactly on the tangent plane, so it occupies none of any chord: both
// estimators read it as unoccluded at every view angle.

#ifndef HEMISPHERE_CHORD_GLSL
#define HEMISPHERE_CHORD_GLSL

// Returns (λ_enter, λ_exit) with λ_exit <= λ_enter when the ray misses the hemisphere.
vec2 hemisphere_chord(Surface c, vec3 ray) {
    float a = dot(ray, ray);
    float b = dot(ray, c.pos);
    float disc = b * b - a * (dot(c.pos, c.pos) - pc.radius * pc.radius);
    float root = sqrt(max(disc, 0.0));
    float l0 = (b - root) / a;
    float l1 = (b + root) / a;
    float h0 = dot(l0 * ray - c.pos, c.normal);
    float h1 = dot(l1 * ray - c.pos, c.normal);
    // Every case is computed and one is selected (no branches: see estimator_hbao.glsl); the
    // cut is only chosen where h0 and h1 differ in sign, so h0 - h1 ≠ 0 there.
    float cut = l0 + (l1 - l0) * (h0 / (h0 - h1));
    vec2 chord = h0 > 0.0 ? vec2(l0, cut) : vec2(cut, l1);                // crosses the plane
    chord = (h0 >= 0.0 && h1 >= 0.0) ? vec2(l0, l1) : chord;               // wholly above it
    return (disc <= 0.0 || (h0 <= 0.0 && h1 <= 0.0)) ? vec2(0.0) : chord;  // misses
}

// Range weight of an occluder at distance d from P: 1 up to 0.8 R, falling linearly to 0 at R
// (a continuous step). Occluders farther than R (a thin object far in front of a wall) cast
// nothing: no halo.
float range_weight(float d) { return clamp(5.0 - d * (5.0 / pc.radius), 0.0, 1.0); }

#endif
