#pragma once
// What llvmpipe's lockstep execution makes a SIMD group of rays pay in traverse.glsl's loops.
// llvmpipe runs a fragment shader as masked straight-line code for 8 lanes at once: a loop runs
// until its last lane leaves it, and its body at least once per entry even where no lane needs it
// (docs/design.md §8). The per-ray counters (cells, tests) and their group maxima miss what that
// nesting costs: lanes in different coarse cells wait for each other at every coarse step, so a
// group runs the sum over steps of each step's costliest lane, not the costliest lane's sum. This
// model replays each ray's walk from the CPU mirror (the same cells and lists in the same order)
// into the shader's loop structure and counts the loop passes a group runs, against the passes its
// costliest lane would run alone.

#include <cstddef>
#include <vector>

#include "cpu_traverse.hpp"
#include "grid.hpp"

namespace gridshadow::bench {

/// Passes of traverse.glsl's loops (GS_HAS_FINE), per group of lanes.
struct LoopPasses {
    double coarse = 0;  ///< coarse steps: the main loop's passes
    double skip = 0;    ///< the empty-coarse-cell loop's (GS_SKIP_EMPTY_COARSE; 0 without it)
    double lists = 0;   ///< the list loop's: one per list tested (a leaf's, a shared list, a fine cell's)
    double tests = 0;   ///< the triangle loop's (one per reference, the excluded one too)
    double fine = 0;    ///< the fine walk's: one per fine cell visited, and one where it ends
};

namespace detail {

/// One list-loop pass of one lane: its passes of the triangle loop over that list, then of the
/// fine walk to the next fine cell with triangles (or to the walk's end).
struct ListPass {
    int tests = 0;
    int fine = 0;
};

/// One coarse-loop pass of one lane: its passes of the empty-coarse loop, then its list passes
/// (none where the walk ended in the empty-coarse loop).
struct CoarsePass {
    int skip = 0;
    std::vector<ListPass> lists;
};

/// A lane's passes, loop by loop, in the shader's order. A `while (condition)` loop costs a lane
/// one pass more than its iterations where the condition ends it: llvmpipe tests whether any lane
/// is still active only at the end of the body (gallivm's lp_exec_endloop), so the pass in which
/// the lane finds the condition false runs the body too, masked. A lane that leaves by `break` or
/// `return` costs the passes it ran.
using Lane = std::vector<CoarsePass>;

/// The lane of `ray` walking `gs` (the CPU mirror's visits with the default switches, and the
/// focus box where given), for a shader with or without the empty-coarse loop.
[[nodiscard]] Lane replay_lane(const GridScene& gs, const ShadowRay& ray, bool skip_empty_coarse, const FocusBox* focus);

/// Passes of `lanes` run in lockstep: coarse pass j for every lane that has one, then list pass q
/// for every lane whose coarse pass j has one; each loop as long as its costliest lane and at
/// least once per entry. Without sub-grids (`has_fine` false) there is no fine walk.
[[nodiscard]] LoopPasses lockstep_passes(const std::vector<const Lane*>& lanes, bool skip_empty_coarse, bool has_fine);

}  // namespace detail

struct SimdModel {
    std::size_t groups = 0;       ///< groups with at least one lane that walks
    LoopPasses lockstep;          ///< passes per group in lockstep (the masked minimum included)
    /// Per group and loop, the most passes any of its lanes runs by itself (per loop: the tests'
    /// and the fine walk's maxima may be different lanes').
    LoopPasses costliest_alone;
    double coarse_cells_per_ray = 0, fine_cells_per_ray = 0;  ///< visits per walking ray
};

/// One ray's own loop passes summed over its lane (detail::replay_lane), without the masked
/// minimum a group pays where none of its lanes needs a loop.
[[nodiscard]] LoopPasses lane_passes(const GridScene& gs, const ShadowRay& ray, bool skip_empty_coarse, const FocusBox* focus);

/// Models groups of `group` consecutive rays of `rays` (the segment tracer's SIMD groups) walking
/// `gs` with the default switches; `skip_empty_coarse` is the packed scene's variant. Rays with
/// no walk (they miss the grid box or, with `focus`, the focus box) are lanes that never run, as
/// where the pre-pass answers them (every bench scene's segment pass uses it); groups of only
/// such lanes are left out, as the stencil leaves them.
/// Walks a loop cap cuts (GS_RESUMABLE) are modelled as if they ran to their end in one pass.
[[nodiscard]] SimdModel model_simd_groups(const GridScene& gs, const std::vector<ShadowRay>& rays, std::size_t group,
                                          bool skip_empty_coarse, const FocusBox* focus);

/// Passes of bvh_traverse.glsl's loops (the binary layout), per group of lanes.
struct BvhLoopPasses {
    double nodes = 0;  ///< the node loop's: one per node visit
    /// The leaf-test loop's: per visit the references it loops over (the excluded one too), one
    /// more where the loop runs out, at least one.
    double tests = 0;
};

struct BvhSimdModel {
    std::size_t groups = 0;  ///< groups with at least one lane that walks
    BvhLoopPasses lockstep;  ///< passes per group in lockstep
    BvhLoopPasses costliest_alone;  ///< per group and loop, the most passes one lane runs alone
};

/// One lane of the BVH walk: the leaf-test loop's passes at each node visit, in order (the CPU
/// mirror's visits).
[[nodiscard]] std::vector<int> bvh_lane(const GridScene& gs, const ShadowRay& ray);

/// The BVH peer's walk of groups of `group` consecutive rays of `rays` in lockstep: the node loop
/// runs as long as the group's longest walk and, at each visit, the leaf-test loop as long as its
/// costliest lane there, at least once. Rays that miss both of the root's boxes are lanes that
/// never run (the pre-pass answers them); groups of only such lanes are left out.
[[nodiscard]] BvhSimdModel model_bvh_simd_groups(const GridScene& gs, const std::vector<ShadowRay>& rays, std::size_t group);

}  // namespace gridshadow::bench
