#version 450
// ao_line.comp — separable pass 1 (and the single-axis variants): one line of taps per pixel.
//
// Input:  u_gbuffer, u_frames.
// mode bit 0: the line's axis, 0 = the pixel's local ex, 1 = its local ey = perp(ex).
// mode bit 1: 0 = write OCC_line to u_occ_line (pass 1 of the separable form),
//             1 = write AO = 1 - OCC_line to u_ao_raw (single-axis: the line is the result).
// With half_taps = h the line has k = 2h + 1 taps (HBAO: 2h); single-axis-2k runs it with
// h = k, i.e. twice the taps over the same radius.
//     OCC_x(p) = est({p + t · s · ex(p) : t = -h … h})           (the paper's AO_x, §3)
#include "ao_common.glsl"
#include "estimator.glsl"

layout(set = 0, binding = 2, r32f) uniform writeonly image2D u_occ_line;
layout(set = 0, binding = 3, r32f) uniform writeonly image2D u_ao_raw;

void on_tap(ivec2 q, Surface tap, int t) {}
#include "line_walk.glsl"

void main() {
    load_params();
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (!in_image(p)) return;
    bool write_ao = (KERNEL_MODE & 2) != 0;
    Surface c = fetch_surface(p);
    float occ = 0.0;
    if (!is_background(c)) {
        ivec2 e = frame_dir(p, 0);
        if ((KERNEL_MODE & 1) != 0) e = perp(e);
        occ = est_occlusion(walk_line(p, c, e, tap_step(c.depth), KERNEL_HALF_TAPS));
    }
    if (write_ao) imageStore(u_ao_raw, p, vec4(1.0 - occ));
    else imageStore(u_occ_line, p, vec4(occ));
}
