#version 400 core
// gbuffer.frag: what is visible where. The shadow pass then traces one ray per pixel instead of
// one per rasterized fragment (no work on hidden surfaces).
in vec3 v_world;
layout(location = 0) out int o_triangle;
layout(location = 1) out vec4 o_position;
void main() {
    o_triangle = gl_PrimitiveID;
    o_position = vec4(v_world, 1.0);
}
