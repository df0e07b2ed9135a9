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
#include "loop_cap.hpp"
#include "prepass.hpp"
#include "texture_layout.hpp"

namespace gridshadow {

struct SegmentTracerOptions {
    /// Read shaders from here instead of the embedded copies.
    std::optional<std::filesystem::path> shader_dir{};
    /// Count cells visited and triangles tested per segment (last_counters).
    bool counters = false;
    /// prepass.hpp: answer the segments that miss the grid box in a pass of their own.
    Prepass prepass = Prepass::automatic;
    /// Tests: WalkRequest::emulate_loop_cap.
    int emulate_loop_cap = 0;
    /// Timing only: false compiles the walk out (every segment unblocked; nothing to resume),
    /// the rest of the passes unchanged (WalkRequest::trace): what no traversal can
    /// make faster.
    bool walk = true;
};

struct WalkVariant;

class SegmentTracer {
public:
    /// Needs a current GL context.
    SegmentTracer(const GridScene& gs, const TextureLimits& limits, const SegmentTracerOptions& options = {});
    ~SegmentTracer();
    SegmentTracer(const SegmentTracer&) = delete;
    SegmentTracer& operator=(const SegmentTracer&) = delete;

    /// 1 where the segment is blocked, 0 where not, 3 where unfinished (a loop cap cut the walk
    /// and no resume pass finished it: loop_cap.hpp), in input order.
    [[nodiscard]] std::vector<uint8_t> trace(const std::vector<ShadowRay>& rays);
    /// Whether trace() runs the pre-pass.
    /// The walk's variant the passes were built with (its switches(): the CPU mirror's).
    [[nodiscard]] const WalkVariant& walk() const;
    [[nodiscard]] bool uses_prepass() const;
    /// Milliseconds of the last trace()'s passes (wall clock between glFinish calls, which on
    /// llvmpipe is the GPU's time: see segment_tracer.cpp).
    [[nodiscard]] double last_ms() const;
    /// With `counters`: per segment of the last trace(), (cells visited, triangles tested) as
    /// the shader counted them (GS_COUNTERS), in input order; empty otherwise.
    [[nodiscard]] const std::vector<glm::uvec2>& last_counters() const;
    /// With `counters`: per segment of the last trace(), the most cells and tests of any segment
    /// in its SIMD group (llvmpipe shades kSimdGroup consecutive segments together, every lane for
    /// as long as the longest walk: segment_tracer.cpp), in input order. Its mean against
    /// last_counters()' is how much of the walk's work the lanes waited through.
    [[nodiscard]] std::vector<glm::uvec2> last_group_counters() const;
    /// llvmpipe's lanes with its 256-bit vectors (the default on AVX machines; 4 with
    /// LP_NATIVE_VECTOR_WIDTH=128), the figure the bench reports.
    static constexpr std::size_t kSimdGroup = kShaderGroupPixels;
    /// Resume passes the last trace() drew, and the most it may draw (0: not resumable).
    [[nodiscard]] int last_resume_passes() const;
    [[nodiscard]] int max_resume_passes() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace gridshadow
