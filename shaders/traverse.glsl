// traverse.glsl: the shadow ray walks the coarse grid with a 3D-DDA and, in a cell that has one,
// the cell's shared list and then its fine sub-grid's box; every listed triangle is tested
// against the whole segment, so any hit ends the walk. Mirrored by trace_shadow_ray_cpu() in
// runtime/trace/cpu_traverse.cpp: the same cells and triangles in the same order, the same float
// expressions (the loops are arranged differently, for llvmpipe's SIMD execution).
// docs/design.md §2 C2: safe reciprocals, exit t recomputed from absolute planes (no drift),
// indices clamped, loops bounded by nx+ny+nz+3 steps per level; a jump passes over empty
// cells only.
//
// Variants (generated defines): GS_SINGLE_CELL (the scene is one cell: a plain loop),
// GS_HAS_FINE (the grid has sub-grids), GS_CLIP (clip to the grid box), GS_SKIP_EMPTY,
// GS_SKIP_EMPTY_COARSE (empty coarse cells in a loop of their own), GS_JUMP_EMPTY (jumps
// through empty space, where the grid carries each empty cell's reach), GS_RESUMABLE (the walk
// notices where a driver's loop cap ended it and a later pass continues it there: loop_cap.hpp).

uniform vec3 gs_grid_origin;
uniform vec3 gs_grid_cell_size;
uniform ivec3 gs_grid_res;

// llvmpipe ends every loop of a shader invocation (8 pixels) once all its loops together have
// iterated 65,535 times, silently (docs/design.md §8). With GS_RESUMABLE the walk checks, after
// each loop, whether it ended while its own rule would go on: then it records where it was
// (cut_walk) and answers nothing, the caller stores that (store_cut) and writes shadow code 3, and
// a resume pass (GS_RESUME_PASS, a fresh invocation with a fresh count) continues from g_resume.
// The record is (coarse cell, fine cell + 1 or 0, first reference not tested or -1, the t where the
// ray entered the coarse cell, as bits); x = kFresh in g_resume: start afresh.
#if GS_RESUMABLE
const uint kFresh = GS_RESUME_FRESH;
uvec4 g_resume = uvec4(kFresh);
bool g_cut = false;
uvec4 g_cut_state = uvec4(kFresh);
// GS_CUT_NOTICE_ONLY (the shader include, which cannot resume): the cut is noticed (g_cut) and
// nothing is recorded.
#if !GS_CUT_NOTICE_ONLY
// One texel per pixel, written only where a walk was cut: no output every pixel pays for.
layout(rgba32ui) uniform uimage2D u_resume_state;
#ifndef GS_CLASSIFY_PASS
// A shader with side effects (the image, the counter) gets its stencil test after it unless it
// asks (GL 4.5 section 14.9), so every pixel the pre-pass answered would be traced again for
// nothing. The tracing and resume passes keep the stencil, so the test may come first; the
// pre-pass writes stencil where it keeps a fragment and must not ask.
layout(early_fragment_tests) in;
#endif
#ifndef GS_RESUME_PASS
// Cut walks of the tracing pass: where there are none, no resume work at all (resume_passes.hpp).
layout(binding = GS_CUT_COUNTER_BINDING, offset = 0) uniform atomic_uint u_cuts;
#endif
#endif
void cut_walk(int coarse_cell, int fine_cell, int ref, float t) {
    g_cut = true;
    g_cut_state = uvec4(uint(coarse_cell), uint(fine_cell + 1), uint(ref), floatBitsToUint(t));
#if !GS_CUT_NOTICE_ONLY && !defined(GS_RESUME_PASS)
    atomicCounterIncrement(u_cuts);
#endif
}
#if !GS_CUT_NOTICE_ONLY
void store_cut(ivec2 px) {
    if (g_cut) imageStore(u_resume_state, px, g_cut_state);
}
#endif
// The rest of a list from reference `ref` on (the list itself where ref < 0).
uvec2 list_from(uvec2 list, int ref) { return ref < 0 ? list : uvec2(uint(ref), list.x + list.y - uint(ref)); }
ivec3 cell_of_index(int i, ivec3 res) { return ivec3(i % res.x, (i / res.x) % res.y, i / (res.x * res.y)); }
#ifdef GS_RESUME_PASS
#ifdef GS_COUNTERS
// The pass's own cost attachment, read only at the pixel that writes it: defined after a
// texture barrier (GL 4.5 section 9.3.1, one read and one write per texel).
uniform usampler2D u_cost_in;
#endif
// The resume pass runs only on pixels whose walk was cut (stencil): where it was, and the
// counters so far.
void resume_at(ivec2 px) {
    g_resume = imageLoad(u_resume_state, px);
#ifdef GS_COUNTERS
    uvec2 so_far = texelFetch(u_cost_in, px, 0).xy;
    g_cells_visited = int(so_far.x);
    g_tris_tested = int(so_far.y);
#endif
}
#endif
#endif
// Infinity for axes the ray does not move along (never a constant division by zero).
float gs_inf() { return uintBitsToFloat(0x7F800000u); }

float safe_inv(float d) { return 1.0 / (abs(d) > 1e-30 ? d : (d < 0.0 ? -1e-30 : 1e-30)); }

float grid_plane(float origin, float size, int k) {
    precise float scaled = float(k) * size;
    precise float p = origin + scaled;
    return p;
}

// One level of the walk (the coarse grid or a sub-grid) as the DDA sees it.
struct Level {
    vec3 origin;
    vec3 cell_size;
    ivec3 res;
    vec3 inv_cell_size;  // 1 / cell_size: where a jump lands (advance)
};

Level make_level(vec3 origin, vec3 cell_size, ivec3 res) {
    return Level(origin, cell_size, res, vec3(1.0) / cell_size);
}

// The walk's per-axis arithmetic is written once per axis, by hand, never as a loop over the three
// axes: a driver that caps loops counts every loop's iterations, and only the walk's own loops
// carry the check that notices a cut (docs/design.md §6, "Cut walks and resume passes").

// t where the ray leaves cell k of one axis through the plane it moves towards.
float exit_t(float origin, float size, int k, float o, float inv, int stp) {
    precise float p = grid_plane(origin, size, k + (stp > 0 ? 1 : 0));
    precise float ta = (p - o) * inv;
    return stp == 0 ? gs_inf() : ta;
}

// t where the ray leaves cells k (one per axis) through the planes it moves towards, all three
// axes at once: a component picked by a per-lane axis from a uniform (the coarse level's) would
// be a gather from llvmpipe's constant buffer, a component of this vector is a select.
vec3 exit_t3(Level l, ivec3 k, vec3 o, vec3 inv, ivec3 stp) {
    return vec3(exit_t(l.origin.x, l.cell_size.x, k.x, o.x, inv.x, stp.x),
                exit_t(l.origin.y, l.cell_size.y, k.y, o.y, inv.y, stp.y),
                exit_t(l.origin.z, l.cell_size.z, k.z, o.z, inv.z, stp.z));
}

// The cell of one axis holding o + t * dir, clamped into the level as a float (int() of a float
// outside int's range is undefined).
int locate_axis(float origin, float size, int res, float o, float dir, float t) {
    precise float scaled = t * dir;
    precise float p = o + scaled;
    precise float rel = (p - origin) / size;
    return int(clamp(floor(rel), 0.0, float(res - 1)));
}

// The cell holding o + t * dir and its exit t per axis.
void locate(Level l, vec3 o, vec3 dir, vec3 inv, ivec3 stp, float t, out ivec3 cell, out vec3 t_next) {
    cell = ivec3(locate_axis(l.origin.x, l.cell_size.x, l.res.x, o.x, dir.x, t),
                 locate_axis(l.origin.y, l.cell_size.y, l.res.y, o.y, dir.y, t),
                 locate_axis(l.origin.z, l.cell_size.z, l.res.z, o.z, dir.z, t));
    t_next = exit_t3(l, cell, o, inv, stp);
}

// Where a jump lands on one axis: the cell of o + t_leave * dir, kept between the cells it
// jumped from and to.
int land_axis(float origin, float inv_size, float o, float dir, float t_leave, int from, int to) {
    precise float scaled = t_leave * dir;
    precise float p = o + scaled;
    precise float rel = (p - origin) * inv_size;
    return int(clamp(floor(rel), float(min(from, to)), float(max(from, to))));
}

// Linear index of a cell in a level of resolution res (x fastest), as cell_linear_index().
int cell_index(ivec3 cell, ivec3 res) { return cell.x + res.x * (cell.y + res.y * cell.z); }

// How far the walk may jump from a cell it found no hit in: an empty cell's record holds its
// chessboard distance d to the nearest cell that is not empty (empty_reach.hpp, written by the
// packer where the reference range would be), so the cube of radius d - 1 around it is empty.
int jump_radius(uvec2 cell) {
#if GS_SKIP_EMPTY
    return cell.y == 0u ? max(int(cell.x) - 1, 0) : 0;
#else
    return 0;
#endif
}

// The DDA's move out of `cell`: with r = 0 one step to the neighbour through the nearest exit
// plane; with r > 0 out of the cube of radius r around it (clamped to the level) through the
// cube's first exit plane, the other axes' cells located where the ray leaves and kept inside
// the cube. False when the segment ends first (t_end) or the move leaves the level; t_leave is
// where the ray leaves. Mirrored by Walk::dda in cpu_traverse.cpp.
bool advance(Level l, vec3 o, vec3 dir, vec3 inv, ivec3 stp, int r, float t_end, inout ivec3 cell,
             inout vec3 t_next, out float t_leave) {
#if GS_JUMP_EMPTY
    // Without branches on r (llvmpipe runs both sides of a branch anyway): with r = 0 the far
    // cell is the cell itself, its exit t is t_next's, and the clamp keeps the other axes'
    // cells, so this is the plain step below, bit for bit.
    ivec3 far_cell = clamp(cell + stp * r, ivec3(0), l.res - 1);
    vec3 t_far = exit_t3(l, far_cell, o, inv, stp);
    int a = t_far.x <= t_far.y ? (t_far.x <= t_far.z ? 0 : 2) : (t_far.y <= t_far.z ? 1 : 2);
    t_leave = t_far[a];
    if (min(t_leave, t_end) >= t_end) return false;
    ivec3 next = ivec3(land_axis(l.origin.x, l.inv_cell_size.x, o.x, dir.x, t_leave, cell.x, far_cell.x),
                       land_axis(l.origin.y, l.inv_cell_size.y, o.y, dir.y, t_leave, cell.y, far_cell.y),
                       land_axis(l.origin.z, l.inv_cell_size.z, o.z, dir.z, t_leave, cell.z, far_cell.z));
    next[a] = far_cell[a] + stp[a];
    // Every axis checked (the others are in range): no per-lane pick from the level's uniforms.
    if (any(lessThan(next, ivec3(0))) || any(greaterThanEqual(next, l.res))) return false;
    cell = next;
    t_next = exit_t3(l, cell, o, inv, stp);
    return true;
#else
    int a = t_next.x <= t_next.y ? (t_next.x <= t_next.z ? 0 : 2) : (t_next.y <= t_next.z ? 1 : 2);
    t_leave = t_next[a];
    if (min(t_leave, t_end) >= t_end) return false;
    bvec3 moved = equal(ivec3(a), ivec3(0, 1, 2));
    cell += ivec3(moved) * stp;
    if (any(lessThan(cell, ivec3(0))) || any(greaterThanEqual(cell, l.res))) return false;
    t_next = mix(t_next, exit_t3(l, cell, o, inv, stp), moved);
    return true;
#endif
}

#if GS_CLUSTERS
vec3 g_box_inv;  // box_inv3 of the ray's direction, for the clusters' boxes (set by trace_shadow_ray)
#endif

// Tests the references of `cell` against the segment; true at a hit. `next` is the first
// reference not tested: the list's end unless a loop cap ended the loop (cut_short). With
// GS_CLUSTERS a cluster's box (list_clusters.hpp) is tested where it starts, and a cluster whose
// box the segment misses is passed in one step.
bool test_cell(uvec2 cell, WatertightRay wr, vec3 dir, float t_max, int exclude, out int next) {
    int begin = int(cell.x);
    int end = begin + int(cell.y);
    next = end;
#if GS_SKIP_EMPTY
    if (cell.y == 0u) return false;
#endif
    int r = begin;
    while (r < end) {
        vec4 v0 = fetch_ref_texel(3 * r);
#if GS_CLUSTERS
        vec4 v1 = fetch_ref_texel(3 * r + 1);
        vec4 v2 = fetch_ref_texel(3 * r + 2);
        int n = floatBitsToInt(v2.w);
        float t_in;
        int box = floatBitsToInt(v1.w);
        if (n > 0 && !segment_meets_box(fetch_ref_texel(box).xyz, fetch_ref_texel(box + 1).xyz, wr.origin, g_box_inv, t_max, t_in)) {
            r += n;
        } else {
            if (floatBitsToInt(v0.w) != exclude) {
#ifdef GS_COUNTERS
                ++g_tris_tested;
#endif
                if (intersect_watertight(wr, v0.xyz, v1.xyz, v2.xyz, 0.0, t_max)) return true;
            }
            ++r;
        }
#else
        if (floatBitsToInt(v0.w) != exclude) {
#ifdef GS_COUNTERS
            ++g_tris_tested;
#endif
            if (intersect_watertight(wr, v0.xyz, fetch_ref_texel(3 * r + 1).xyz, fetch_ref_texel(3 * r + 2).xyz, 0.0, t_max))
                return true;
        }
        ++r;
#endif
        GS_LOOP_END
    }
    next = r;
    return false;
}

bool cut_short(uvec2 list, int next) { return next < int(list.x) + int(list.y); }

vec3 safe_inv3(vec3 d) { return vec3(safe_inv(d.x), safe_inv(d.y), safe_inv(d.z)); }

// The part [t_enter, t_box_exit] of o + t * dir, t in [0, t_max], inside the grid box (empty
// when t_enter > t_box_exit); inv = safe_inv3(dir).
// One axis's slab [lo, hi] narrows [t_in, t_out].
void clip_slab(float lo, float hi, float o, float inv, inout float t_in, inout float t_out) {
    precise float t0 = (lo - o) * inv;
    precise float t1 = (hi - o) * inv;
    t_in = max(t_in, min(t0, t1));
    t_out = min(t_out, max(t0, t1));
}

void grid_box_span(vec3 o, vec3 inv, float t_max, out float t_enter, out float t_box_exit) {
    t_enter = 0.0;
    t_box_exit = t_max;
    clip_slab(gs_grid_origin.x, grid_plane(gs_grid_origin.x, gs_grid_cell_size.x, gs_grid_res.x), o.x, inv.x, t_enter, t_box_exit);
    clip_slab(gs_grid_origin.y, grid_plane(gs_grid_origin.y, gs_grid_cell_size.y, gs_grid_res.y), o.y, inv.y, t_enter, t_box_exit);
    clip_slab(gs_grid_origin.z, grid_plane(gs_grid_origin.z, gs_grid_cell_size.z, gs_grid_res.z), o.z, inv.z, t_enter, t_box_exit);
}

// Narrows [t_in, t_out] to where o + t * dir (inv = safe_inv3(dir)) is inside [lo, hi] widened by
// the fine margin on every side: a float clip then cannot miss what lies near the box's faces (a
// sub-grid's box, the focus box). Mirrored by clip_to_box() in cpu_traverse.cpp.
void clip_to_widened_box(vec3 lo, vec3 hi, vec3 o, vec3 inv, inout float t_in, inout float t_out) {
    precise vec3 l = lo - vec3(GS_GRID_DELTA);
    precise vec3 h = hi + vec3(GS_GRID_DELTA);
    clip_slab(l.x, h.x, o.x, inv.x, t_in, t_out);
    clip_slab(l.y, h.y, o.y, inv.y, t_in, t_out);
    clip_slab(l.z, h.z, o.z, inv.z, t_in, t_out);
}

/// False only where trace_shadow_ray(o, dir, t_max, ...) is false without walking a cell: with
/// GS_CLIP, a segment that misses the grid box (the same expressions decide both). A pass
/// leaves such rays out of the tracing pass with the stencil test: llvmpipe then skips whole
/// groups of them, which a branch in the tracing shader cannot (it runs every branch masked).
bool shadow_ray_enters_grid(vec3 o, vec3 dir, float t_max) {
#if GS_CLIP && !GS_SINGLE_CELL
    float t_enter, t_box_exit;
    grid_box_span(o, safe_inv3(dir), t_max, t_enter, t_box_exit);
    return t_enter <= t_box_exit;
#else
    return true;
#endif
}

/// True where trace_shadow_ray(o, dir, t_max, exclude) must walk; false where its answer is
/// known without a walk, and then `blocked` is that answer. With GS_CLIP a segment that misses
/// the grid box is not blocked. With a focus box (focus_box.hpp) a segment that misses it can be
/// blocked only by the GS_FOCUS_BIG big casters, which are tested here as the walk would test
/// them in its cells. The pre-pass answers such rays, so the stencil keeps them out of the
/// tracing pass (whole groups of 8 on llvmpipe, where no branch could skip the walk's code).
bool shadow_ray_needs_walk(vec3 o, vec3 dir, float t_max, int exclude, out bool blocked) {
    blocked = false;
    if (!shadow_ray_enters_grid(o, dir, t_max)) return false;
#if GS_FOCUS_BIG > 0
    // Widened once more, as a sub-grid's box (its casters' bounds are widened by 2 delta already).
    float t_in = 0.0, t_out = t_max;
    clip_to_widened_box(GS_FOCUS_LO, GS_FOCUS_HI, o, safe_inv3(dir), t_in, t_out);
    if (t_in <= t_out) return true;
#ifndef GS_NO_WALK  // the timing floor answers these unblocked too: it traces nothing
    WatertightRay wr = make_watertight_ray(o, dir);
    const int ids[GS_FOCUS_BIG] = GS_FOCUS_BIG_IDS;
    const vec3 v[3 * GS_FOCUS_BIG] = GS_FOCUS_BIG_VERTICES;
    // No `continue` here: with one, llvmpipe keeps the loop, which is slower (measured:
    // docs/performance.md).
    for (int k = 0; k < GS_FOCUS_BIG; ++k) {
        bool other = ids[k] != exclude;
#ifdef GS_COUNTERS
        if (other) ++g_tris_tested;
#endif
        if (other && intersect_watertight(wr, v[3 * k], v[3 * k + 1], v[3 * k + 2], 0.0, t_max))
            blocked = true;
    }
#endif
    return false;
#else
    return true;
#endif
}

/// True if a caster other than `exclude` blocks o + t * dir for t in (0, t_max).
bool trace_shadow_ray(vec3 o, vec3 dir, float t_max, int exclude) {
    WatertightRay wr = make_watertight_ray(o, dir);
#if GS_CLUSTERS
    g_box_inv = box_inv3(dir);
#endif
#if GS_SINGLE_CELL
#ifdef GS_COUNTERS
    ++g_cells_visited;
#if GS_RESUMABLE
    if (g_resume.x != kFresh) --g_cells_visited;  // the pass that was cut counted it
#endif
#endif
    uvec2 all = fetch_cell(0);
#if GS_RESUMABLE
    all = list_from(all, int(g_resume.z));
#endif
    int next;
    if (test_cell(all, wr, dir, t_max, exclude, next)) return true;
#if GS_RESUMABLE
    if (cut_short(all, next)) cut_walk(0, -1, next, 0.0);
#endif
    return false;
#else
    vec3 inv = safe_inv3(dir);
    ivec3 stp = ivec3(dir.x > 0.0 ? 1 : (dir.x < 0.0 ? -1 : 0), dir.y > 0.0 ? 1 : (dir.y < 0.0 ? -1 : 0),
                      dir.z > 0.0 ? 1 : (dir.z < 0.0 ? -1 : 0));
    // The walk must start where the segment enters the grid; with GS_CLIP it also stops where
    // the segment leaves it, and a segment that misses the grid box costs nothing.
    float t_enter, t_box_exit;
    grid_box_span(o, inv, t_max, t_enter, t_box_exit);
    float t_end = t_max;
#if GS_CLIP
    if (t_enter > t_box_exit) return false;
    t_end = t_box_exit;
#endif
    Level coarse = make_level(gs_grid_origin, gs_grid_cell_size, gs_grid_res);
    ivec3 cell;
    vec3 t_next;
    locate(coarse, o, dir, inv, stp, t_enter, cell, t_next);
    float t = t_enter;
#if GS_RESUMABLE
    // A resumed walk starts in the coarse cell where it was cut, with the t it entered it at
    // (the sub-grid's span depends on it) and at the fine cell and reference it had reached.
    int resume_fine = -1, resume_ref = -1;
    if (g_resume.x != kFresh) {
        cell = cell_of_index(int(g_resume.x), gs_grid_res);
        t_next = exit_t3(coarse, cell, o, inv, stp);
        t = uintBitsToFloat(g_resume.w);
        resume_fine = int(g_resume.y) - 1;
        resume_ref = int(g_resume.z);
#ifdef GS_COUNTERS
        --g_cells_visited;  // the pass that was cut counted this cell
#endif
    }
#endif
    int max_steps = gs_grid_res.x + gs_grid_res.y + gs_grid_res.z + 3;
    int i = 0;
    bool walk_ended = false;  // by the walk's own rule (the segment or the grid ends)
    for (; i < max_steps; ++i) {
#ifdef GS_COUNTERS
        ++g_cells_visited;
#endif
        float t_exit = min(min(t_next.x, t_next.y), min(t_next.z, t_end));
        int ci = cell_index(cell, gs_grid_res);
        uvec2 c = fetch_cell(ci);
#if GS_SKIP_EMPTY && GS_SKIP_EMPTY_COARSE
        // Empty cells are passed in a loop of their own, a DDA step and a record fetch each
        // (llvmpipe runs a loop body at least once, so an empty cell would otherwise cost a
        // masked pass of the whole body). Always without sub-grids; with them only where most
        // coarse cells are empty (TraceVariant::skip_empty_coarse), as the loop's own masked
        // pass costs every coarse step.
        while (c.y == 0u) {
            float t_leave;
            if (i + 1 >= max_steps) return false;
            if (!advance(coarse, o, dir, inv, stp, jump_radius(c), t_end, cell, t_next, t_leave)) return false;
            ++i;
            t = t_leave;
            t_exit = min(min(t_next.x, t_next.y), min(t_next.z, t_end));
#ifdef GS_COUNTERS
            ++g_cells_visited;
#endif
            ci = cell_index(cell, gs_grid_res);
            c = fetch_cell(ci);
            GS_LOOP_END
        }
#if GS_RESUMABLE
        if (c.y == 0u) {
            cut_walk(ci, -1, -1, t);
            return false;
        }
#endif
#endif
#if GS_HAS_FINE
        // llvmpipe runs every branch for all 8 lanes and every loop body at least once, so the
        // triangle loop has one call site: a leaf's list is one pass of the loop below, a split
        // cell's shared list its first pass and each fine cell with triangles the next ones.
        uvec2 list = c;
#if GS_RESUMABLE
        int list_fine = -1;  // the fine cell `list` belongs to; -1: the coarse cell's own list
        if (resume_fine < 0 && (c.y & GS_SUBGRID_FLAG) == 0u) list = list_from(c, resume_ref);
#endif
        bool walking = false;
        Subgrid g = Subgrid(vec3(0.0), 0, vec3(1.0), ivec3(1), uvec2(0u));
        ivec3 f_cell = ivec3(0);
        vec3 f_next = vec3(0.0);
        float f_end = t_exit;
        if ((c.y & GS_SUBGRID_FLAG) != 0u) {
            g = fetch_subgrid(int(c.x));
            list = g.shared_list;
#if GS_RESUMABLE
            if (resume_fine < 0) list = list_from(list, resume_ref);
#endif
            // The fine cells tile a box inside the coarse cell: walk only where the segment
            // crosses it, enlarged by the fine margin (a segment an ulp outside a face it shares
            // with the coarse cell still walks the boundary cells, whose lists cover that margin).
            float f_begin = t;
            vec3 g_far = vec3(grid_plane(g.origin.x, g.cell_size.x, g.res.x), grid_plane(g.origin.y, g.cell_size.y, g.res.y),
                              grid_plane(g.origin.z, g.cell_size.z, g.res.z));
            clip_to_widened_box(g.origin, g_far, o, inv, f_begin, f_end);
            walking = f_begin <= f_end;
            locate(make_level(g.origin, g.cell_size, g.res), o, dir, inv, stp, f_begin, f_cell, f_next);
        }
        Level fine = make_level(g.origin, g.cell_size, g.res);
        // Fine cells this coarse cell may still enter (each pass but the last uses one up, so the
        // loop is bounded); the first is located, the others stepped to.
        int f_left = walking ? g.res.x + g.res.y + g.res.z + 3 : 0;
        bool f_located = true;
#if GS_RESUMABLE
        if (resume_fine >= 0) {
            // Cut in fine cell resume_fine: the rest of its list, then on from it.
            f_cell = cell_of_index(resume_fine, g.res);
            f_next = exit_t3(fine, f_cell, o, inv, stp);
            list = fetch_cell(g.cells_begin + resume_fine);
            if (list.y != 0u) list = list_from(list, resume_ref);
            list_fine = resume_fine;
            f_located = false;
        }
        resume_fine = -1;
        resume_ref = -1;
#endif
        bool more = false;
        for (;;) {
            int next;
            if (test_cell(list, wr, dir, t_max, exclude, next)) return true;
#if GS_RESUMABLE
            if (cut_short(list, next)) {
                cut_walk(ci, list_fine, next, t);
                return false;
            }
#endif
            // The next fine cell with triangles; an empty one costs a step and a record fetch.
            more = false;
            bool f_ended = false;  // by the fine walk's own rule
            while (f_left > 0) {
                if (!f_located) {
                    // `list` is the record of the fine cell the walk is in.
                    float f_leave;
                    if (!advance(fine, o, dir, inv, stp, jump_radius(list), f_end, f_cell, f_next, f_leave)) {
                        f_ended = true;
                        break;
                    }
                }
                f_located = false;
                --f_left;
#ifdef GS_COUNTERS
                ++g_cells_visited;
#endif
                int fi = cell_index(f_cell, g.res);
                list = fetch_cell(g.cells_begin + fi);
#if GS_RESUMABLE
                list_fine = fi;
#endif
#if GS_SKIP_EMPTY
                if (list.y != 0u) { more = true; break; }
#else
                more = true;
                break;
#endif
                GS_LOOP_END
            }
#if GS_RESUMABLE
            if (!f_ended && !more && f_left > 0) {
                cut_walk(ci, list_fine, int(list.x), t);  // in an empty fine cell: on from it
                return false;
            }
#endif
            if (!more) break;
            GS_LOOP_END
        }
#if GS_RESUMABLE
        if (more) {  // cut with a fine cell's list still to test
            cut_walk(ci, list_fine, int(list.x), t);
            return false;
        }
#endif
#else
#if GS_RESUMABLE
        c = list_from(c, resume_ref);
        resume_ref = -1;
#endif
        int next;
        if (test_cell(c, wr, dir, t_max, exclude, next)) return true;
#if GS_RESUMABLE
        if (cut_short(c, next)) {
            cut_walk(ci, -1, next, t);
            return false;
        }
#endif
#endif
        float t_leave;
        if (!advance(coarse, o, dir, inv, stp, jump_radius(c), t_end, cell, t_next, t_leave)) {
            walk_ended = true;
            break;
        }
        t = t_leave;
        GS_LOOP_END
    }
#if GS_RESUMABLE
    if (!walk_ended && i < max_steps) {
#ifdef GS_COUNTERS
        ++g_cells_visited;  // counted by this pass, as every other cut counts its cell
#endif
        cut_walk(cell_index(cell, gs_grid_res), -1, -1, t);
    }
#endif
    return false;
#endif
}
