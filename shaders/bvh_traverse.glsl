// bvh_traverse.glsl: the BVH peer's walk (Method::bvh), in place of traverse.glsl: a binary BVH
// whose nodes hold both children's boxes (bvh.hpp), walked with a short stack, nearest child
// first; every leaf met is tested against the whole segment with the same watertight test, so any
// hit ends the walk. Mirrored by trace_shadow_ray_bvh_cpu() in runtime/trace/bvh_traverse.cpp:
// the same nodes and triangles in the same order, the same float expressions.
// The slab test is box.glsl's (conservative), the loop is
// bounded by the node count (each inner node is visited at most once per ray), the stack by the
// BVH's depth. A walk a driver's loop cap ends early answers "blocked": a shadow, never a hole
// (the exact check reports it as acne).

// The leaf reference r against the segment (the excluded triangle not tested, not counted).
bool test_reference(int r, WatertightRay wr, float t_max, int exclude) {
    vec4 v0 = fetch_ref_texel(3 * r);
    if (floatBitsToInt(v0.w) == exclude) return false;
#ifdef GS_COUNTERS
    ++g_tris_tested;
#endif
    return intersect_watertight(wr, v0.xyz, fetch_ref_texel(3 * r + 1).xyz, fetch_ref_texel(3 * r + 2).xyz, 0.0, t_max);
}

#if GS_BVH_WIDTH == 4
// The 4-wide layout (BvhNode4, tried beside the binary one): node i's eight texels hold lo.x,
// hi.x, lo.y, hi.y, lo.z, hi.z of its four children, their links and their counts.
void wide_spans(int i, vec3 o, vec3 inv, float t_max, out bvec4 hit, out vec4 t_in, out uvec4 links, out uvec4 counts) {
    vec4 lx = uintBitsToFloat(fetch_node_texel(8 * i)), hx = uintBitsToFloat(fetch_node_texel(8 * i + 1));
    vec4 ly = uintBitsToFloat(fetch_node_texel(8 * i + 2)), hy = uintBitsToFloat(fetch_node_texel(8 * i + 3));
    vec4 lz = uintBitsToFloat(fetch_node_texel(8 * i + 4)), hz = uintBitsToFloat(fetch_node_texel(8 * i + 5));
    links = fetch_node_texel(8 * i + 6);
    counts = fetch_node_texel(8 * i + 7);
    for (int k = 0; k < 4; ++k) {
        float t;
        hit[k] = segment_meets_box(vec3(lx[k], ly[k], lz[k]), vec3(hx[k], hy[k], hz[k]), o, inv, t_max, t);
        t_in[k] = t;
    }
}

bool shadow_ray_enters_grid(vec3 o, vec3 dir, float t_max) {
#if GS_CLIP
    bvec4 hit;
    vec4 t_in;
    uvec4 links, counts;
    wide_spans(0, o, box_inv3(dir), t_max, hit, t_in, links, counts);
    return any(hit);
#else
    return true;
#endif
}

// Mirrored by trace_wide() in bvh_traverse.cpp: the leaves met in slot order, then the inner
// children met nearest first, the others pushed farthest first.
bool trace_shadow_ray(vec3 o, vec3 dir, float t_max, int exclude) {
    WatertightRay wr = make_watertight_ray(o, dir);
    vec3 inv = box_inv3(dir);
    int stack[GS_BVH_STACK];
    int sp = 0;
    int node = 0;
    for (int i = 0; i < GS_BVH_NODES; ++i) {
#ifdef GS_COUNTERS
        ++g_cells_visited;
#endif
        bvec4 hit;
        vec4 t_in;
        uvec4 links, counts;
        wide_spans(node, o, inv, t_max, hit, t_in, links, counts);
        bvec4 leaf = notEqual(counts & uvec4(GS_BVH_LEAF), uvec4(0u));
        uvec4 size = uvec4(hit.x && leaf.x ? counts.x & ~GS_BVH_LEAF : 0u, hit.y && leaf.y ? counts.y & ~GS_BVH_LEAF : 0u,
                           hit.z && leaf.z ? counts.z & ~GS_BVH_LEAF : 0u, hit.w && leaf.w ? counts.w & ~GS_BVH_LEAF : 0u);
        int s0 = int(size.x), s1 = s0 + int(size.y), s2 = s1 + int(size.z), total = s2 + int(size.w);
        int k = 0;
        while (k < total) {
            int r = k < s0 ? int(links.x) + k
                  : (k < s1 ? int(links.y) + (k - s0) : (k < s2 ? int(links.z) + (k - s1) : int(links.w) + (k - s2)));
            if (test_reference(r, wr, t_max, exclude)) return true;
            ++k;
            GS_LOOP_END
        }
        if (k < total) return true;  // as in the binary walk below
        int order[4];
        int m = 0;
        for (int c = 0; c < 4; ++c) {
            if (!hit[c] || leaf[c]) continue;
            int j = m++;
            while (j > 0 && t_in[order[j - 1]] > t_in[c]) {
                order[j] = order[j - 1];
                --j;
            }
            order[j] = c;
        }
        if (m > 0) {
            for (int j = m - 1; j > 0; --j) stack[sp++] = int(links[order[j]]);
            node = int(links[order[0]]);
        } else if (sp > 0) {
            node = stack[--sp];
        } else {
            return false;
        }
        GS_LOOP_END
    }
    return true;  // as the binary walk below: only where a loop cap ended it
}
#else
// Node `i`'s four texels: x, y, z of both boxes (child 0 lo, hi, child 1 lo, hi), then
// (child 0, child 1, count 0, count 1).
struct BvhNodeTexels {
    uvec4 x, y, z, links;
};

BvhNodeTexels fetch_bvh_node(int i) {
    return BvhNodeTexels(fetch_node_texel(4 * i), fetch_node_texel(4 * i + 1), fetch_node_texel(4 * i + 2),
                         fetch_node_texel(4 * i + 3));
}

// Both children of `n` against the segment.
void node_spans(BvhNodeTexels n, vec3 o, vec3 inv, float t_max, out bvec2 hit, out vec2 t_in) {
    float t0, t1;
    hit.x = segment_meets_box(uintBitsToFloat(uvec3(n.x.x, n.y.x, n.z.x)), uintBitsToFloat(uvec3(n.x.y, n.y.y, n.z.y)), o, inv,
                       t_max, t0);
    hit.y = segment_meets_box(uintBitsToFloat(uvec3(n.x.z, n.y.z, n.z.z)), uintBitsToFloat(uvec3(n.x.w, n.y.w, n.z.w)), o, inv,
                       t_max, t1);
    t_in = vec2(t0, t1);
}

/// False only where trace_shadow_ray(o, dir, t_max, ...) is false without a walk: with GS_CLIP,
/// a segment that meets neither of the root's boxes (the same expressions decide both).
bool shadow_ray_enters_grid(vec3 o, vec3 dir, float t_max) {
#if GS_CLIP
    bvec2 hit;
    vec2 t_in;
    node_spans(fetch_bvh_node(0), o, box_inv3(dir), t_max, hit, t_in);
    return any(hit);
#else
    return true;
#endif
}

/// True if a caster other than `exclude` blocks o + t * dir for t in (0, t_max).
bool trace_shadow_ray(vec3 o, vec3 dir, float t_max, int exclude) {
    WatertightRay wr = make_watertight_ray(o, dir);
    vec3 inv = box_inv3(dir);
    int stack[GS_BVH_STACK];
    int sp = 0;
    int node = 0;
    for (int i = 0; i < GS_BVH_NODES; ++i) {
#ifdef GS_COUNTERS
        ++g_cells_visited;
#endif
        BvhNodeTexels n = fetch_bvh_node(node);
        bvec2 hit;
        vec2 t_in;
        node_spans(n, o, inv, t_max, hit, t_in);
        bvec2 leaf = notEqual(n.links.zw & uvec2(GS_BVH_LEAF), uvec2(0u));
        // The leaves met, child 0's references then child 1's, in one loop (one call site of
        // the triangle test: llvmpipe runs every call site for all its lanes).
        uvec2 size = uvec2(hit.x && leaf.x ? n.links.z & ~GS_BVH_LEAF : 0u, hit.y && leaf.y ? n.links.w & ~GS_BVH_LEAF : 0u);
        int total = int(size.x + size.y);
        int k = 0;
        while (k < total) {
            int r = k < int(size.x) ? int(n.links.x) + k : int(n.links.y) + (k - int(size.x));
            if (test_reference(r, wr, t_max, exclude)) return true;
            ++k;
            GS_LOOP_END
        }
        if (k < total) return true;  // the loop cap ended the tests: a shadow, never a hole
        bvec2 inner = bvec2(hit.x && !leaf.x, hit.y && !leaf.y);
        if (all(inner)) {
            bool first0 = t_in.x <= t_in.y;
            stack[sp++] = int(first0 ? n.links.y : n.links.x);
            node = int(first0 ? n.links.x : n.links.y);
        } else if (any(inner)) {
            node = int(inner.x ? n.links.x : n.links.y);
        } else if (sp > 0) {
            node = stack[--sp];
        } else {
            return false;
        }
        GS_LOOP_END
    }
    return true;  // only where a loop cap ended the walk: a shadow, never a hole
}
#endif

/// True where trace_shadow_ray must walk; false where the answer is known (`blocked`) without:
/// a segment that meets none of the root's boxes is not blocked.
bool shadow_ray_needs_walk(vec3 o, vec3 dir, float t_max, int exclude, out bool blocked) {
    blocked = false;
    return shadow_ray_enters_grid(o, dir, t_max);
}
