#version 450
// shadow.vert — depth-only pass from a light: the shadow map of one light.
// Input: the G-buffer pass's vertex buffer (position at location 0; the rest is ignored).
// Push constant: the light's view-projection (world → the light's Vulkan clip space).
layout(location = 0) in vec3 in_position;
layout(push_constant) uniform ShadowPush { mat4 light_view_proj; } pc;
void main() { gl_Position = pc.light_view_proj * vec4(in_position, 1.0); }
