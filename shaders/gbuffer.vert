#version 400 core
// gbuffer.vert: scene triangles, three unshared vertices each, so gl_PrimitiveID is the global
// triangle id (docs/design.md §2 C4).
layout(location = 0) in vec3 a_position;
uniform mat4 u_clip_from_world;
void main() {
    gl_Position = u_clip_from_world * vec4(a_position, 1.0);
}
