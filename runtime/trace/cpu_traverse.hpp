#pragma once
// CPU mirror of the shader's shadow-ray traversal (shaders/traverse.glsl, intersect.glsl): the
// same algorithm, the same float expressions in the same order, so tests can check the GPU
// against it and check properties (cells cover the segment) the GPU cannot report.

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "division_error.hpp"
#include "grid.hpp"

namespace gridshadow {

/// Points origin + t * dir for t in (0, t_max); a point light sits at t = 1.
struct ShadowRay {
    glm::vec3 origin{0.0f};
    glm::vec3 dir{0.0f, 0.0f, 1.0f};
    float t_max = 1.0f;
    int exclude = -1;  ///< triangle id never reported as a hit (the fragment's own)
};

struct FocusBox;

/// Which "skip what the scene does not need" paths are taken (each can be switched off for the
/// benchmark's ablation; every combination gives the same answer).
struct TraceSwitches {
    bool clip_to_grid = true;   ///< stop the walk where the ray leaves the grid box
    bool skip_empty = true;     ///< don't fetch the reference range of an empty cell
    /// Jump through empty space where the grid carries its empty cells' reach (skip_empty too).
    bool jump_empty = true;
    bool use_fine = true;       ///< walk sub-grids (false only valid when there are none)
    /// The pre-pass's focus test (focus_box.hpp), as the GPU runs it where the scene has a focus
    /// box: a segment that misses the box is answered by the big casters alone, counted as the
    /// pre-pass counts them. Null: the walk alone (the same answer, more work).
    const FocusBox* focus = nullptr;
    /// Every quotient of the walk and the triangle test as a driver with inexact division computes
    /// it (division_error.hpp); the default is correctly rounded, the shader's arithmetic on llvmpipe.
    DivisionError division;
};

/// What a walk did, counted as traverse.glsl counts it under GS_COUNTERS: cells visited
/// (coarse_steps + fine_steps) and triangles tested (the excluded one not counted).
struct TraceCounters {
    int coarse_steps = 0;
    int fine_steps = 0;
    int triangle_tests = 0;
};

/// One cell the walk visited and the ray parameters over which it was in it.
struct VisitedCell {
    int subgrid = -1;        ///< -1: a coarse cell
    glm::ivec3 ijk{0};       ///< cell index within its level
    float t_enter = 0.0f, t_exit = 0.0f;
    /// A coarse cell with a sub-grid: the fine cells visited in it follow, covering the part of
    /// [t_enter, t_exit] inside the sub-grid's box.
    bool split = false;
    /// An empty cell the walk jumped from: every cell within this many cells of ijk (the
    /// chessboard distance, within the level) is empty, and [t_enter, t_exit] runs to where the
    /// ray leaves that cube (empty_reach.hpp). 0: an ordinary step to the next cell.
    int jump = 0;
};

/// The scene's bounding-box diagonal (1 if empty).
[[nodiscard]] float scene_diagonal(const SceneGeometry& scene);

/// Watertight ray/triangle test (Woop, Benthin, Wald 2013) for t in (t_min, t_max).
[[nodiscard]] bool intersect_watertight(const Triangle& tri, glm::vec3 origin, glm::vec3 dir,
                                        float t_min, float t_max);
/// The same with every quotient as `division` models it.
[[nodiscard]] bool intersect_watertight(const Triangle& tri, glm::vec3 origin, glm::vec3 dir,
                                        float t_min, float t_max, const DivisionError& division);

/// The size of the cluster of gs.grid's lists (list_clusters.hpp) that starts at reference `r`
/// where the segment misses its box, so the walk passes it whole; 0 where none starts there or
/// its box is met. `box_inv`: box_inverse(ray.dir).
[[nodiscard]] uint32_t cluster_passed(const GridScene& gs, uint32_t r, const ShadowRay& ray, glm::vec3 box_inv);

/// True if a caster other than ray.exclude blocks the ray. `visited` (optional) receives every
/// cell walked, in order.
[[nodiscard]] bool trace_shadow_ray_cpu(const GridScene& gs, const ShadowRay& ray,
                                        const TraceSwitches& sw = {}, TraceCounters* counters = nullptr,
                                        std::vector<VisitedCell>* visited = nullptr);

}  // namespace gridshadow
