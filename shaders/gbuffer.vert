#version 400 core
// gbuffer.vert: scene triangles, three unshared vertices each, so gl_PrimitiveID is the global
// triangle id (docs/design.md §2 C4). With smooth shading each corner carries its shading normal.
layout(location = 0) in vec3 a_position;
#ifdef GS_SMOOTH_SHADING
layout(location = 1) in vec3 a_normal;
out vec3 v_normal;
#endif
uniform mat4 u_clip_from_world;
void main() {
#ifdef GS_SMOOTH_SHADING
    v_normal = a_normal;
#endif
    gl_Position = u_clip_from_world * vec4(a_position, 1.0);
}
