#pragma once
// The CPU anchor: Embree 3 tracing exactly the same shadow rays, one ray at a time (rtcOccluded1)
// and in coherent packets (rtcOccluded4/8/16, RTC_INTERSECT_CONTEXT_FLAG_COHERENT), on a fixed
// number of threads, and its BVH build time on the same triangles (benchmark-only dependency).

#include <cstdint>
#include <memory>
#include <vector>

#include "cpu_traverse.hpp"
#include "grid.hpp"

namespace gridshadow::bench {

/// Embree's BVH over a scene's casters. Own-triangle exclusion uses a filter on the primitive id
/// (each ray carries its excluded primitive in its id), like the shader's exclusion by triangle id.
class EmbreeAnchor {
public:
    /// Builds and traces on `threads` threads (Embree's own and the tracing loop's).
    EmbreeAnchor(const SceneGeometry& scene, int threads);
    ~EmbreeAnchor();
    EmbreeAnchor(const EmbreeAnchor&) = delete;
    EmbreeAnchor& operator=(const EmbreeAnchor&) = delete;

    /// Seconds the BVH build (scene commit included) took.
    [[nodiscard]] double build_seconds() const;
    /// Traces `rays` with rtcOccluded1 (TBB, on the anchor's threads); 1 per blocked ray, in
    /// input order.
    [[nodiscard]] std::vector<uint8_t> trace(const std::vector<ShadowRay>& rays);
    /// The same with packets of `width` (4, 8 or 16) consecutive rays, the coherent flag set:
    /// Embree's API for rays like a frame's, in screen tiles.
    [[nodiscard]] std::vector<uint8_t> trace_packets(const std::vector<ShadowRay>& rays, int width);
    /// The threads it runs on.
    [[nodiscard]] int threads() const;
    /// Wall-clock seconds of the last trace().
    [[nodiscard]] double last_seconds() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace gridshadow::bench
