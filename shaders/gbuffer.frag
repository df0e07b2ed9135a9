#version 400 core
// gbuffer.frag: which triangle is visible where. The shadow pass then traces one ray per pixel
// instead of one per rasterized fragment (no work on hidden surfaces), and finds the visible
// point itself on the pixel's view ray (shade.frag): a position attachment would cost its
// clear, its writes and a fetch per pass (docs/performance.md).
layout(location = 0) out int o_triangle;
void main() {
    o_triangle = gl_PrimitiveID;
}
