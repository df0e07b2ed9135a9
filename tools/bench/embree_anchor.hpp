#pragma once
// The CPU anchor: Embree 3 tracing rtcOccluded on exactly the same shadow rays, and its BVH build
// time on the same triangles (benchmark-only dependency).

#include <cstdint>
#include <memory>
#include <vector>

#include "cpu_traverse.hpp"
#include "grid.hpp"

namespace gridshadow::bench {

/// Embree's BVH over a scene's casters. Own-triangle exclusion uses a per-ray filter on the
/// primitive id, like the shader's exclusion by triangle id.
class EmbreeAnchor {
public:
    explicit EmbreeAnchor(const SceneGeometry& scene);
    ~EmbreeAnchor();
    EmbreeAnchor(const EmbreeAnchor&) = delete;
    EmbreeAnchor& operator=(const EmbreeAnchor&) = delete;

    /// Seconds the BVH build (scene commit included) took.
    [[nodiscard]] double build_seconds() const;
    /// Traces `rays` with rtcOccluded1 on all threads (TBB); 1 per blocked ray, in input order.
    [[nodiscard]] std::vector<uint8_t> trace(const std::vector<ShadowRay>& rays);
    /// Wall-clock seconds of the last trace().
    [[nodiscard]] double last_seconds() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace gridshadow::bench
