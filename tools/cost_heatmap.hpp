#pragma once
// The traversal-cost heatmap, defined once: the viewer's display shader takes the ramp as
// uniforms and mirrors cost_to_ramp; gridshadow-render --heatmap colours a read-back frame with
// the same functions, so a PNG and the window show the same colours for the same counts.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include <gridshadow/shadow_renderer.hpp>

namespace gridshadow {

/// Which counter of a frame's cost image a heatmap shows.
enum class CostChannel { cells, triangles };

/// How counts map onto the heat ramp: 0 -> first stop, `max` (and above) -> last stop.
struct CostScale {
    CostChannel channel = CostChannel::cells;
    float max = 64.0f;
    /// log(1 + v) / log(1 + max) instead of v / max: long tails stay readable.
    bool log = true;
    bool operator==(const CostScale&) const = default;
};

/// The ramp's top when none is given: 64 cells visited, 256 triangles tested.
[[nodiscard]] float default_cost_max(CostChannel channel);

/// Heatmap ramp from no cost to the scale's maximum: dark blue, blue, cyan, green, yellow, red,
/// white. Evenly spaced stops, ordered from cold to hot with white at the top, so "more work"
/// reads hotter (not always brighter: red is darker than yellow).
inline constexpr std::array<glm::vec3, 7> kHeatRamp{{
    {0.05f, 0.03f, 0.20f},
    {0.10f, 0.25f, 0.85f},
    {0.05f, 0.75f, 0.90f},
    {0.20f, 0.85f, 0.25f},
    {0.98f, 0.88f, 0.15f},
    {0.90f, 0.20f, 0.10f},
    {1.00f, 1.00f, 1.00f},
}};

/// Where no geometry is (no ray), the heatmap keeps the frame's colour times this: the
/// background stays recognisable but quiet.
inline constexpr float kHeatBackgroundDim = 0.35f;

/// The ramp at t in [0, 1] (clamped), linear between stops; the shader does the same.
[[nodiscard]] glm::vec3 heat_color(float t);

/// The heat ramp position of count `v` under `scale`, in [0, 1]; the shader's formula.
[[nodiscard]] float cost_to_ramp(float v, const CostScale& scale);

/// llvmpipe with 256-bit vectors shades a 4x4 block of pixels (aligned in window coordinates,
/// y up) as two SIMD groups of 4x2, and every lane of a group runs until the group's longest
/// walk ends. This is `f.cost` (W*H*2, row 0 the top row) with each pixel's counters replaced by
/// the most of its group's: a lower bound on the work the driver does for that pixel (the lanes
/// move in lockstep, so each step costs the group its costliest lane's step, and the sum of those
/// can exceed any one lane's total).
[[nodiscard]] std::vector<uint32_t> simd_group_cost(const FrameImages& f);

/// Whether a renderer (GlContext::description()) runs the 4x2 groups simd_group_cost assumes:
/// llvmpipe with 256-bit vectors (LP_NATIVE_VECTOR_WIDTH=128 or a CPU without AVX gives
/// groups of 4, other drivers their own).
[[nodiscard]] bool has_simd_groups_of_4x2(const std::string& renderer);

/// The heatmap of `cost` (W*H*2, as FrameImages::cost) over frame `f`: RGBA8, row 0 the top row;
/// pixels without geometry get f's colour dimmed by kHeatBackgroundDim.
[[nodiscard]] std::vector<uint8_t> cost_heatmap(const FrameImages& f, std::span<const uint32_t> cost,
                                                const CostScale& scale);

}  // namespace gridshadow
