#pragma once
// The CPU anchor: Embree 3 tracing rtcOccluded on exactly the same shadow rays, and its BVH build
// time on the same triangles (benchmark-only dependency).

#include <cstdint>
#include <vector>

#include "cpu_traverse.hpp"
#include "grid.hpp"

namespace gridshadow::bench {

struct EmbreeResult {
    double build_seconds = 0.0;
    double trace_seconds = 0.0;
    std::vector<uint8_t> blocked;  ///< per ray
};

/// Builds Embree's BVH over the casters and traces `rays` (all threads), `repeat` times; the
/// fastest trace is reported. Own-triangle exclusion uses a per-ray filter on the geometry id.
[[nodiscard]] EmbreeResult embree_trace(const SceneGeometry& scene, const std::vector<ShadowRay>& rays, int repeat);

}  // namespace gridshadow::bench
