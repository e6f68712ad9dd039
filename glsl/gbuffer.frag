#version 450
// gbuffer.frag — writes the G-buffer texel (n.x, n.y, n.z, z): the unit view-space normal,
// turned to face the camera, and the linear view depth z = -P.z (see ao_common.glsl).
// A zero or non-finite interpolated normal (degenerate input) falls back to the face normal
// from screen-space derivatives, so the G-buffer never holds a NaN.
// Built twice: plain (AO only), and with GBUFFER_ALBEDO defined, which also writes the diffuse
// albedo to a second target for the final shading.
layout(location = 0) in vec3 v_view_pos;
layout(location = 1) in vec3 v_view_normal;
layout(location = 0) out vec4 out_gbuffer;
#ifdef GBUFFER_ALBEDO
layout(location = 2) in vec3 v_albedo;
layout(location = 1) out vec4 out_albedo;
#endif

void main() {
    vec3 n = v_view_normal;
    float len2 = dot(n, n);
    if (!(len2 > 1e-12) || isinf(len2)) {
        n = cross(dFdx(v_view_pos), dFdy(v_view_pos));
        len2 = dot(n, n);
        if (!(len2 > 0.0) || isinf(len2)) {
            n = vec3(0.0, 0.0, 1.0);
            len2 = 1.0;
        }
    }
    n *= inversesqrt(len2);
    if (dot(n, v_view_pos) > 0.0) n = -n;   // two-sided: face the camera
    out_gbuffer = vec4(n, -v_view_pos.z);
#ifdef GBUFFER_ALBEDO
    out_albedo = vec4(clamp(v_albedo, 0.0, 1.0), 1.0);
#endif
}
