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
    o_normal = vec4(v_normal, 0.0);
#endif
}
