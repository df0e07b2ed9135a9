#include "cost_heatmap.hpp"

#include "loop_cap.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gridshadow {

float default_cost_max(CostChannel channel) { return channel == CostChannel::cells ? 64.0f : 256.0f; }

glm::vec3 heat_color(float t) {
    const float x = std::clamp(t, 0.0f, 1.0f) * static_cast<float>(kHeatRamp.size() - 1);
    const std::size_t i = std::min(static_cast<std::size_t>(x), kHeatRamp.size() - 2);
    const float f = x - static_cast<float>(i);
    return kHeatRamp[i] * (1.0f - f) + kHeatRamp[i + 1] * f;
}

float cost_to_ramp(float v, const CostScale& scale) {
    const float m = std::max(scale.max, 1.0f);
    const float t = scale.log ? std::log(1.0f + v) / std::log(1.0f + m) : v / m;
    return std::clamp(t, 0.0f, 1.0f);
}

bool has_simd_groups_of_4x2(const std::string& renderer) {
    return renderer.find("llvmpipe") != std::string::npos && renderer.find("256 bits") != std::string::npos;
}

std::vector<uint32_t> simd_group_cost(const FrameImages& f) {
    const auto w = static_cast<std::size_t>(f.width), h = static_cast<std::size_t>(f.height);
    if (f.cost.size() != w * h * 2) throw std::invalid_argument("simd_group_cost: the frame has no cost counters");
    // Group of row r: window row y = h - 1 - r (y up), groups of 4 columns by 2 window rows
    // (tests/test_cost_heatmap.cpp probes the driver for exactly these).
    static_assert(4 * 2 == kShaderGroupPixels);
    const std::size_t groups_x = (w + 3) / 4, groups_y = (h + 1) / 2;
    std::vector<uint32_t> most(groups_x * groups_y * 2, 0);
    auto group = [&](std::size_t r, std::size_t x) { return ((h - 1 - r) / 2 * groups_x + x / 4) * 2; };
    for (std::size_t r = 0; r < h; ++r)
        for (std::size_t x = 0; x < w; ++x)
            for (std::size_t c = 0; c < 2; ++c) {
                uint32_t& m = most[group(r, x) + c];
                m = std::max(m, f.cost[(r * w + x) * 2 + c]);
            }
    std::vector<uint32_t> out(f.cost.size());
    for (std::size_t r = 0; r < h; ++r)
        for (std::size_t x = 0; x < w; ++x)
            for (std::size_t c = 0; c < 2; ++c) out[(r * w + x) * 2 + c] = most[group(r, x) + c];
    return out;
}

std::vector<uint8_t> cost_heatmap(const FrameImages& f, std::span<const uint32_t> cost, const CostScale& scale) {
    const std::size_t n = static_cast<std::size_t>(f.width) * static_cast<std::size_t>(f.height);
    if (cost.size() != n * 2 || f.shadow.size() != n || f.rgba.size() != n * 4)
        throw std::invalid_argument("cost_heatmap: the images do not have the frame's size");
    auto byte = [](float v) { return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
    std::vector<uint8_t> out(n * 4);
    const std::size_t channel = scale.channel == CostChannel::cells ? 0 : 1;
    for (std::size_t i = 0; i < n; ++i) {
        if (f.shadow[i] == 255) {  // no geometry, no ray
            for (std::size_t c = 0; c < 3; ++c)
                out[i * 4 + c] = byte(static_cast<float>(f.rgba[i * 4 + c]) / 255.0f * kHeatBackgroundDim);
        } else {
            const glm::vec3 col = heat_color(cost_to_ramp(static_cast<float>(cost[i * 2 + channel]), scale));
            for (int c = 0; c < 3; ++c) out[i * 4 + static_cast<std::size_t>(c)] = byte(col[c]);
        }
        out[i * 4 + 3] = 255;
    }
    return out;
}

}  // namespace gridshadow
