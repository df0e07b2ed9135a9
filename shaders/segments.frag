// segments.frag: traces arbitrary segments for tests and benchmarks. Segment i is texels 2i
// (origin.xyz, exclude id as int bits in w) and 2i + 1 (dir.xyz, t_max) of u_segments; its
// answer goes to the pixel that segment_pixel() in runtime/render/segment_tracer.cpp gives it (runs of
// 16 in 4x4 blocks, so one SIMD group holds neighbouring rays): 1 if blocked, 0 if not, 3 if
// unfinished (shade.frag) (and, with GS_COUNTERS, what the walk did).
uniform samplerBuffer u_segments;
uniform int u_columns;
uniform int u_count;
layout(location = 0) out uint o_blocked;
#ifdef GS_COUNTERS
layout(location = 1) out uvec2 o_cost;  // cells visited, triangles tested
#endif

// The segment whose answer pixel px holds: the inverse of segment_pixel() in segment_tracer.cpp.
int segment_index(ivec2 px) {
    int block = (px.y / GS_SEGMENT_BLOCK) * (u_columns / GS_SEGMENT_BLOCK) + px.x / GS_SEGMENT_BLOCK;
    return block * GS_SEGMENT_BLOCK * GS_SEGMENT_BLOCK + (px.y % GS_SEGMENT_BLOCK) * GS_SEGMENT_BLOCK + px.x % GS_SEGMENT_BLOCK;
}

void main() {
    int i = segment_index(ivec2(gl_FragCoord.xy));
#ifdef GS_RESUME_PASS
    resume_at(ivec2(gl_FragCoord.xy));
#endif
    o_blocked = 255u;
    if (i < u_count) {
        vec4 a = texelFetch(u_segments, 2 * i);
        vec4 b = texelFetch(u_segments, 2 * i + 1);
#ifdef GS_CLASSIFY_PASS
        // The first of two passes: answers the segments that need no walk and leaves the
        // others (stencil 1) to the tracing pass.
        bool blocked;
        if (shadow_ray_needs_walk(a.xyz, b.xyz, b.w, floatBitsToInt(a.w), blocked)) discard;
        o_blocked = blocked ? 1u : 0u;
#elif defined(GS_NO_WALK)
        // Timing floor (SegmentTracerOptions::walk): the walk compiled out, the segment still read
        // (never true for a segment: t_max > 0, the excluded id >= -1).
        o_blocked = b.w <= 0.0 || floatBitsToInt(a.w) < -1 ? 1u : 0u;
#else
        o_blocked = trace_shadow_ray(a.xyz, b.xyz, b.w, floatBitsToInt(a.w)) ? 1u : 0u;
#if GS_RESUMABLE
        store_cut(ivec2(gl_FragCoord.xy));
        if (g_cut) o_blocked = 3u;
#endif
#endif
    }
#ifdef GS_COUNTERS
    o_cost = uvec2(uint(g_cells_visited), uint(g_tris_tested));
#endif
}
