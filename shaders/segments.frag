// segments.frag: traces arbitrary segments for tests and benchmarks. Pixel i (row-major) reads
// segment i as two RGBA32F texels (origin.xyz, exclude id as float bits in w; dir.xyz, t_max)
// and writes 1 if blocked, 0 if not (and, with GS_COUNTERS, what the walk did).
uniform sampler2D u_segments;  // width 2 * columns, one segment per pixel pair
uniform int u_columns;
uniform int u_count;
layout(location = 0) out uint o_blocked;
#ifdef GS_COUNTERS
layout(location = 1) out uvec2 o_cost;  // cells visited, triangles tested
#endif
void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    int i = px.y * u_columns + px.x;
    o_blocked = 255u;
    if (i < u_count) {
        vec4 a = texelFetch(u_segments, ivec2(2 * px.x, px.y), 0);
        vec4 b = texelFetch(u_segments, ivec2(2 * px.x + 1, px.y), 0);
        o_blocked = trace_shadow_ray(a.xyz, b.xyz, b.w, floatBitsToInt(a.w)) ? 1u : 0u;
    }
#ifdef GS_COUNTERS
    o_cost = uvec2(uint(g_cells_visited), uint(g_tris_tested));
#endif
}
