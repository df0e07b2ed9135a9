#pragma once
// CPU mirror of the BVH peer's walk (shaders/bvh_traverse.glsl): the same nodes in the same order,
// the same float expressions, so the GPU's answers and counts can be checked against it.

#include <string>
#include <vector>

#include "cpu_traverse.hpp"
#include "grid.hpp"

namespace gridshadow {

/// What a BVH walk did, counted as bvh_traverse.glsl counts it under GS_COUNTERS: inner nodes
/// visited (the "cells" of the grid's counters) and triangles tested (the excluded one not counted).
struct BvhCounters {
    int nodes = 0;
    int triangle_tests = 0;
};

/// One node visit of the walk as its leaf-test loop runs it: the references it looped over (the
/// excluded one too) and whether one of them hit (the walk returns there).
struct BvhVisit {
    int references = 0;
    bool hit = false;
};

/// True if a caster other than ray.exclude blocks the ray, walking gs.bvh (which must not be
/// empty). `visits` (optional) receives every node visit, in order.
[[nodiscard]] bool trace_shadow_ray_bvh_cpu(const GridScene& gs, const ShadowRay& ray, BvhCounters* counters = nullptr,
                                            std::vector<BvhVisit>* visits = nullptr);

/// The #define lines of a BVH's walk: its stack size and loop bound.
[[nodiscard]] std::string glsl_bvh_defines(const Bvh& bvh);

}  // namespace gridshadow
