#version 400 core
// gbuffer.frag: which triangle is visible where. The shadow pass then traces one ray per pixel
// instead of one per rasterized fragment (no work on hidden surfaces), and finds the visible
// point itself on the pixel's view ray (shade.frag): a position attachment would cost its
// clear, its writes and a fetch per pass (docs/performance.md). With smooth shading the
// interpolated shading normal too: shading only, the shadow ray never reads it.
layout(location = 0) out int o_triangle;
#ifdef GS_SMOOTH_SHADING
in vec3 v_normal;
layout(location = 1) out vec4 o_normal;
#endif
void main() {
    o_triangle = gl_PrimitiveID;
#ifdef GS_SMOOTH_SHADING
    // Octahedral in two halfs (GL_RG16F: 4 bytes a pixel, a quarter of a degree at worst): the
    // unit normal onto |x| + |y| + |z| = 1, the lower half folded over; (0, 0) and no length
    // stand for "none" (a degenerate triangle).
    float len = length(v_normal);
    vec3 n = len > 0.0 ? v_normal / (abs(v_normal.x) + abs(v_normal.y) + abs(v_normal.z)) : vec3(0.0);
    vec2 e = n.z >= 0.0 ? n.xy : (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
    o_normal = vec4(len > 0.0 ? e : vec2(2.0), 0.0, 0.0);
#endif
}
