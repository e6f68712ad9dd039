#version 450
// gbuffer.vert — transforms a mesh into view space for the G-buffer pass.
// Input: position, normal and diffuse albedo per vertex (world space; meshes are pre-placed).
// Built twice, like gbuffer.frag: with GBUFFER_ALBEDO defined it passes the albedo on.
// Push constants: view matrix (world → view) and projection (view → Vulkan clip space, y down,
// depth 0..1).
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
#ifdef GBUFFER_ALBEDO
layout(location = 2) in vec3 in_albedo;
#endif

layout(push_constant) uniform GbufferPush {
    mat4 view;
    mat4 proj;
} pc;

layout(location = 0) out vec3 v_view_pos;
layout(location = 1) out vec3 v_view_normal;
#ifdef GBUFFER_ALBEDO
layout(location = 2) out vec3 v_albedo;
#endif

void main() {
    vec4 view_pos = pc.view * vec4(in_position, 1.0);
    v_view_pos = view_pos.xyz;
    // The view matrix is a rigid motion, so its 3×3 part maps normals too.
    v_view_normal = mat3(pc.view) * in_normal;
#ifdef GBUFFER_ALBEDO
    v_albedo = in_albedo;
#endif
    gl_Position = pc.proj * view_pos;
}
