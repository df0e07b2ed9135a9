#include "display_colors.hpp"

#include <algorithm>

namespace gridshadow::viewer {

glm::vec3 heat_color(float t) {
    const float x = std::clamp(t, 0.0f, 1.0f) * static_cast<float>(kHeatRamp.size() - 1);
    const std::size_t i = std::min(static_cast<std::size_t>(x), kHeatRamp.size() - 2);
    const float f = x - static_cast<float>(i);
    return kHeatRamp[i] * (1.0f - f) + kHeatRamp[i + 1] * f;
}

}  // namespace gridshadow::viewer
