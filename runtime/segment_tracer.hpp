#pragma once
// Traces arbitrary shadow segments on the GPU with the product's traversal shaders (one segment
// per pixel of an offscreen target), for tests against the CPU mirror and for benchmarks.

#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "cpu_traverse.hpp"
#include "grid.hpp"
#include "texture_layout.hpp"

namespace gridshadow {

class SegmentTracer {
public:
    /// The pre-pass answers the segments that miss the grid box, so that the tracing pass (with
    /// the stencil test) runs only on the others. `automatic`: where it can pay, i.e. the scene
    /// has a walk to clip (not a single cell) and geometry beyond the grid box
    /// (geometry_beyond_grid: segments from surface points there can miss the box).
    enum class Prepass { automatic, always, never };

    /// Needs a current GL context. `shader_dir`: read shaders from there instead of the
    /// embedded copies.
    SegmentTracer(const GridScene& gs, const TextureLimits& limits,
                  const std::optional<std::filesystem::path>& shader_dir = std::nullopt,
                  bool counters = false, Prepass prepass = Prepass::automatic);
    ~SegmentTracer();
    SegmentTracer(const SegmentTracer&) = delete;
    SegmentTracer& operator=(const SegmentTracer&) = delete;

    /// 1 where the segment is blocked, 0 where not, in input order.
    [[nodiscard]] std::vector<uint8_t> trace(const std::vector<ShadowRay>& rays);
    /// Whether trace() runs the pre-pass.
    [[nodiscard]] bool uses_prepass() const;
    /// GPU milliseconds of the last trace() (timer query), both passes.
    [[nodiscard]] double last_ms() const;
    /// With `counters`: per segment of the last trace(), (cells visited, triangles tested) as
    /// the shader counted them (GS_COUNTERS), in input order; empty otherwise.
    [[nodiscard]] const std::vector<glm::uvec2>& last_counters() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace gridshadow
