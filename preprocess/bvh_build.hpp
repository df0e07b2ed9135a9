#pragma once
// The BVH peer's builder: Embree's rtcBuildBVH (binned SAH, with spatial splits at high quality)
// over a scene's casters, flattened into the node layout the GPU walks (bvh.hpp). Embree is a
// well-kept SAH builder; the layout and the conservative boxes are ours (docs/design.md §3, "The
// BVH peer").

#include <cstdint>

#include "grid.hpp"

namespace gridshadow {

struct BvhBuildOptions {
    /// Spatial splits (Embree's RTC_BUILD_QUALITY_HIGH: a triangle may be listed in several
    /// leaves, each with the box of its part); false: binned SAH over whole triangles (MEDIUM).
    bool spatial_splits = true;
    /// Most references a leaf holds (at most kBvhMaxLeaf).
    uint32_t max_leaf = 4;
    /// The SAH's costs of one node visit and one triangle test, relative.
    float traversal_cost = 1.0f;
    float intersection_cost = 1.0f;
    /// Children per node: 2 (the product's layout) or 4 (Bvh::wide, tried beside it).
    int width = 2;
};

/// The BVH over the casters of `scene`. Seconds the build took in `seconds` (optional).
[[nodiscard]] Bvh build_bvh(const SceneGeometry& scene, const BvhBuildOptions& options = {}, double* seconds = nullptr);

}  // namespace gridshadow
