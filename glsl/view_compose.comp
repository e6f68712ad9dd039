#version 450
// view_compose.comp — the picture `sepao view` presents: the chosen variant's frame, or the full
// form and the variant side by side, or their difference, or the Yee map of the two, scaled
// from the render resolution to the window.
//
// Inputs, each at the render resolution src_size: the variant's and the full form's final
// shading (rgba8, sRGB-encoded, as final.png), AO (r32f, 1 = open) and bent normal (rgba16f, view
// space, 0 on background), and the Yee map (r32f, 1 where the difference is visible). Output: u_out at the window's size, holding the values to
// display. Built twice (build.rs): for an 8-bit UNORM swapchain u_out is rgba8 and holds the
// sRGB-encoded values final.png and ao.png store, so the blit onto the swapchain only swizzles
// and the presented bytes are the files' bytes; with PICTURE_LINEAR (an _SRGB swapchain, which
// encodes what is written to it) u_out is rgba16f and holds linear values, which the blit
// encodes back (exact on lavapipe; a GPU's sRGB encoding may round an 8-bit value by one).
//
// Per window pixel q, the render pixel read is p = ⌊q · src_size / out_size⌋ (nearest: at a
// render scale of 1 the window shows the render's pixels exactly). A pixel's value c(p) is, by
// pc.show: its final colour (0), AO(p)^power as grey (1, what ao.png stores), or the bent normal
// as bent.png encodes it (2: b · 0.5 + 0.5, background black). Then, by mode:
//     VIEW_MODE_ONE:         c_variant(p)
//     VIEW_MODE_SPLIT:       c_full(p) left of the divider x = pc.split_x, c_variant(p) right of it,
//                            and a 2-pixel orange divider line (seen on white AO and on dark shading alike)
//     VIEW_MODE_DIFFERENCE:  min(1, |c_variant(p) − c_full(p)| × pc.gain)
//     VIEW_MODE_YEE:         red where the Yee map is 1, else c_variant(p) dimmed to half
layout(local_size_x = 16, local_size_y = 16, local_size_z = 1) in;
#include "ao_layout.glsl"

layout(set = 0, binding = VIEW_BINDING_FINAL_VARIANT, rgba8) uniform readonly image2D u_final_variant;
layout(set = 0, binding = VIEW_BINDING_AO_VARIANT, r32f) uniform readonly image2D u_ao_variant;
layout(set = 0, binding = VIEW_BINDING_FINAL_FULL, rgba8) uniform readonly image2D u_final_full;
layout(set = 0, binding = VIEW_BINDING_AO_FULL, r32f) uniform readonly image2D u_ao_full;
layout(set = 0, binding = VIEW_BINDING_YEE, r32f) uniform readonly image2D u_yee;
layout(set = 0, binding = VIEW_BINDING_BENT_VARIANT, rgba16f) uniform readonly image2D u_bent_variant;
layout(set = 0, binding = VIEW_BINDING_BENT_FULL, rgba16f) uniform readonly image2D u_bent_full;
#ifdef PICTURE_LINEAR
layout(set = 0, binding = VIEW_BINDING_OUT, rgba16f) uniform writeonly image2D u_out;
#else
layout(set = 0, binding = VIEW_BINDING_OUT, rgba8) uniform writeonly image2D u_out;
#endif

layout(push_constant) uniform ComposePush {
    ivec2 out_size;
    ivec2 src_size;
    int mode;        // VIEW_MODE_*
    int show;        // 0: the final shading; 1: the AO as grey; 2: the bent normal
    int pad;
    float split_x;   // the divider, in window pixels
    float gain;      // the difference's gain
    float ao_power;  // grey = AO^power
} pc;

vec3 srgb_decode(vec3 encoded) {
    vec3 lo = encoded / 12.92;
    vec3 hi = pow((encoded + 0.055) / 1.055, vec3(2.4));
    return mix(hi, lo, lessThanEqual(encoded, vec3(0.04045)));
}

vec3 picture(bool full, ivec2 p) {
    if (pc.show == 2) {
        vec3 b = full ? imageLoad(u_bent_full, p).xyz : imageLoad(u_bent_variant, p).xyz;
        return b == vec3(0.0) ? vec3(0.0) : clamp(b * 0.5 + 0.5, 0.0, 1.0);
    }
    if (pc.show == 1) {
        float ao = full ? imageLoad(u_ao_full, p).r : imageLoad(u_ao_variant, p).r;
        return vec3(pow(clamp(ao, 0.0, 1.0), pc.ao_power));
    }
    return full ? imageLoad(u_final_full, p).rgb : imageLoad(u_final_variant, p).rgb;
}

void main() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(q, pc.out_size))) return;
    ivec2 p = min(q * pc.src_size / pc.out_size, pc.src_size - 1);
    vec3 c;
    if (pc.mode == VIEW_MODE_SPLIT) {
        float x = float(q.x) + 0.5;
        c = abs(x - pc.split_x) < 1.0 ? vec3(1.0, 128.0 / 255.0, 0.0) : picture(x < pc.split_x, p);
    } else if (pc.mode == VIEW_MODE_DIFFERENCE) {
        c = min(abs(picture(false, p) - picture(true, p)) * pc.gain, vec3(1.0));
    } else if (pc.mode == VIEW_MODE_YEE) {
        c = imageLoad(u_yee, p).r > 0.5 ? vec3(1.0, 0.1, 0.1) : 0.5 * picture(false, p);
    } else {
        c = picture(false, p);
    }
#ifdef PICTURE_LINEAR
    imageStore(u_out, q, vec4(srgb_decode(c), 1.0));
#else
    imageStore(u_out, q, vec4(c, 1.0));
#endif
}
