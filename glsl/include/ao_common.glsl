// ao_common.glsl — what every AO compute kernel shares: bindings, push constants, G-buffer
// access, view-space reconstruction, the interleaved frames and the integer tap layout.
//
// Conventions (the same in the Rust CPU reference, src/reference/):
//   * View space is right-handed: camera at the origin looking down -z, +y up.
//   * Pixel (x, y) has y pointing down the image; its centre is (x + 0.5, y + 0.5).
//   * G-buffer texel = (n.x, n.y, n.z, z): the unit view-space normal, turned to face the camera,
//     and the linear view depth z = -P.z > 0. z = 0 marks background (no geometry).
//   * f is the focal length in pixels, (cx, cy) the principal point; a pixel's view ray is
//     D(x, y) = ((x + 0.5 - cx) / f, -(y + 0.5 - cy) / f, -1), so the surface point is P = z · D.
//   * Occlusion OCC ∈ [0, 1] (1 = fully occluded); images named ao_* hold AO = 1 - OCC.
//
// Tap layout. A kernel of size k (odd) has h = (k - 1) / 2 steps per half-line. The k×k window
// of the paper's Eq. (1) is scaled to the projected AO radius: the step between taps is
//     s = r_px / h = (R · f / z_p) / h  pixels        (push constant step_scale = R · f / h),
// so the window always spans the sphere of radius R around P, whatever its distance. To make
// the GPU and the CPU reference land on exactly the same pixels, tap positions are integer
// arithmetic: s is quantised to 1/4 px and capped at MAX_STEP_PX, frame directions are
// quantised to 1/4096 (the frame table), and the tap at t steps along e is
//     q = p + floor(t · s4 · e4096 / 2^14 + 1/2),      clamped to the image.
//
// Depth MIP (SAO [MHB12], XeGTAO), when KERNEL_MIP_LEVELS = L > 0: a far tap reads a coarser
// copy of the G-buffer. A tap whose offset from p is d pixels (|t|·s on a line, max(|a|, |b|)·s
// on the grid) reads level l = clamp(⌊log2 d⌋ - 3, 0, L), so taps within 16 px read the
// G-buffer itself. Level l is a point sample of the G-buffer, not an average (an averaged depth
// lies on no surface): its texel c holds the pixel src_l(c) = min(c·2^l + 2^(l-1), size - 1),
// the middle of the block it stands for (depth_mip.comp). So a tap at q becomes the tap at the
// pixel src_l(q >> l), with that pixel's ray: the same surface as at full resolution, snapped
// to the level's grid. What the chain buys is memory traffic: the far taps, spread over the
// screen, read a small image.

#ifndef AO_COMMON_GLSL
#define AO_COMMON_GLSL
#extension GL_EXT_control_flow_attributes : require   // [[unroll]] on the tap loops
#extension GL_EXT_samplerless_texture_functions : require   // texelFetch on the depth MIP

// Workgroup size: specialisation constants 4 and 5, chosen per device by the host
// (src/render/ao.rs, workgroup_size); 16 × 16 unless set.
layout(local_size_x = 16, local_size_y = 16, local_size_z = 1) in;
layout(local_size_x_id = 4, local_size_y_id = 5) in;

layout(set = 0, binding = 0, rgba32f) uniform readonly image2D u_gbuffer;
// Frame table: for pattern cell c and direction j, element c * dir_count + j is a unit screen
// direction in 1/4096 units. The local x axis is ex = element c * dir_count; ey = perp(ex).
// A texel buffer, not a storage buffer: on lavapipe its fetch is cheaper (docs/shaders.md).
layout(set = 0, binding = 1) uniform itextureBuffer u_frames;
// The depth MIP: G-buffer level l (1 … L) at mip level l - 1; level 0 is sized so that level
// l has at least ⌈size / 2^l⌉ texels. Bound to a 1×1 placeholder when no plan has a MIP.
layout(set = 0, binding = 6) uniform texture2D u_gbuffer_mip;

// The per-dispatch parameters (`AoPush` in src/render/plan.rs, field for field). Kernels read
// them through `pc`, a private copy that main() fills first (load_params): on lavapipe a
// push-constant read is a bounds-checked per-lane load that the JIT does not hoist out of
// loops, so reading the block inside the tap loops cost a gather and a division per tap.
struct AoPush {
    ivec2 size;          // image size in pixels
    vec2  principal;     // (cx, cy) in pixels
    float inv_focal;     // 1 / f
    float radius;        // R, AO radius in view-space units
    float step_scale;    // R · f / h: tap step in pixels is step_scale / z_p
    int   half_taps;     // h: steps per half-line
    int   pattern;       // m: the interleaved pattern is m × m pixels
    int   dir_count;     // directions per pattern cell in the frame table
    int   mode;          // kernel-specific, see each kernel's header (kernels read KERNEL_MODE)
    float weight_sigma;  // geometric weight tolerance, as a fraction of R (transport and blur)
    int   tap_layout;    // TAP_LAYOUT_WORLD or TAP_LAYOUT_PIXEL (tap_step)
    int   mip_levels;    // L: depth MIP levels the taps may read, 0 = none (fetch_tap)
};
layout(push_constant) uniform AoPushBlock { AoPush params; } u_push;
AoPush pc;
void load_params() { pc = u_push.params; }

// Specialisation constants: the host sets them to the same values as the push constants of
// the same name, so the compiler drops the code paths of other modes and knows every loop's
// trip count (one pipeline per configuration, built before anything is timed).
layout(constant_id = 0) const int KERNEL_MODE = 0;       // = pc.mode
layout(constant_id = 1) const int KERNEL_HALF_TAPS = 1;  // = pc.half_taps
layout(constant_id = 2) const int KERNEL_DIR_COUNT = 1;  // = pc.dir_count
layout(constant_id = 3) const int KERNEL_PATTERN = 4;    // = pc.pattern
layout(constant_id = 6) const int KERNEL_MIP_LEVELS = 0; // = pc.mip_levels (4 and 5: workgroup)

const float MAX_STEP_PX = 1024.0;
const int   DIR_ONE_SHIFT = 12;   // frame directions are in units of 2^-12
const int   STEP_SUBPIXEL = 4;    // tap steps are in units of 1/4 px
const int   TAP_SHIFT = DIR_ONE_SHIFT + 2;   // 14: the direction's 12 and the step's 2 fractional bits

// One G-buffer sample: the surface point and its normal.
struct Surface {
    vec3  pos;     // view-space position P
    vec3  normal;  // unit view-space normal n
    float depth;   // linear depth z (0 = background)
};

bool in_image(ivec2 q) { return all(greaterThanEqual(q, ivec2(0))) && all(lessThan(q, pc.size)); }

// The un-normalised view ray through pixel q's centre; its z component is -1, so a point at
// linear depth z on it is z · view_ray(q).
vec3 view_ray(ivec2 q) {
    vec2 c = (vec2(q) + 0.5 - pc.principal) * pc.inv_focal;
    return vec3(c.x, -c.y, -1.0);
}

Surface fetch_surface(ivec2 q) {
    vec4 g = imageLoad(u_gbuffer, q);
    Surface s;
    s.depth = g.w;
    s.normal = g.xyz;
    s.pos = g.w * view_ray(q);
    return s;
}

bool is_background(Surface s) { return !(s.depth > 0.0); }

// Pattern cell of pixel p in the m × m interleaved pattern [KH01]; m is a power of two, so
// the modulo is a mask (an integer division per pixel is costly on SIMD CPUs like lavapipe).
int pattern_cell(ivec2 p) {
    ivec2 cell = p & (KERNEL_PATTERN - 1);
    return cell.x + KERNEL_PATTERN * cell.y;
}

ivec2 frame_dir(ivec2 p, int j) { return texelFetch(u_frames, pattern_cell(p) * KERNEL_DIR_COUNT + j).xy; }
ivec2 perp(ivec2 e) { return ivec2(-e.y, e.x); }

// Tap step s in 1/4 px for a centre at depth z. World layout: the window is scaled to the sphere
// of radius R around P, s = (R f / h) / z, capped. Pixel layout, the paper's Eq. (1): one tap a
// pixel, s = 1, so k is the window's side in pixels and R only bounds which occluders count.
const int TAP_LAYOUT_WORLD = 0;
const int TAP_LAYOUT_PIXEL = 1;
int tap_step(float depth) {
    if (pc.tap_layout == TAP_LAYOUT_PIXEL) return STEP_SUBPIXEL;
    return int(min(pc.step_scale / depth, MAX_STEP_PX) * float(STEP_SUBPIXEL));
}

// The pixel t steps along direction e (1/4096 units) from p, for a step of s4 quarter-pixels.
ivec2 tap_pixel(ivec2 p, ivec2 offset_fixed) {
    ivec2 q = p + ((offset_fixed + (1 << (TAP_SHIFT - 1))) >> TAP_SHIFT);
    return clamp(q, ivec2(0), pc.size - 1);
}
ivec2 line_tap(ivec2 p, int s4, ivec2 e, int t) { return tap_pixel(p, t * s4 * e); }

// The depth MIP level a tap reads, for an offset of reach4 quarter pixels (see the header).
const int MIP_LOG_OFFSET = 3;
const int DEPTH_MIP_MAX_LEVELS = 5;   // DEPTH_MIP_LEVELS in src/render/plan.rs
int mip_level(int reach4) { return clamp(findMSB(reach4 >> 2) - MIP_LOG_OFFSET, 0, KERNEL_MIP_LEVELS); }
// The pixel whose G-buffer texel level `level` holds for the block of q: src_l(q >> l).
ivec2 mip_snap(ivec2 q, int level) {
    if (level == 0) return q;
    return min(((q >> level) << level) + (1 << (level - 1)), pc.size - 1);
}
// The tap at q (a pixel mip_snap returned), read from its level: the same texel as
// fetch_surface(q), from a smaller image.
Surface fetch_level(ivec2 q, int level) {
    if (level == 0) return fetch_surface(q);
    vec4 g = texelFetch(u_gbuffer_mip, q >> level, level - 1);
    Surface s;
    s.depth = g.w;
    s.normal = g.xyz;
    s.pos = g.w * view_ray(q);
    return s;
}

// Geometric similarity of a neighbour q to the centre c, used to transport occlusion (pass 2)
// and by the blur: a plane-distance weight and a normal weight, both continuous.
//     w = max(0, 1 - (|(Q - P)·n_p| / (σ R))²) · max(0, n_p·n_q)^8
float geometric_weight(Surface c, Surface q) {
#if defined(FLOOR_KERNEL)
    return q.depth;   // the floor twin (estimator_floor.glsl): keeps the fetch, drops the maths
#endif
    if (is_background(q)) return 0.0;
    float plane_dist = abs(dot(q.pos - c.pos, c.normal)) * (1.0 / (pc.weight_sigma * pc.radius));
    float w_plane = max(0.0, 1.0 - plane_dist * plane_dist);
    float cn = max(0.0, dot(c.normal, q.normal));
    float cn2 = cn * cn;
    float cn4 = cn2 * cn2;
    return w_plane * (cn4 * cn4);
}

#endif
