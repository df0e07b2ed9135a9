#pragma once
// Screenshots of the window: the back buffer, read before the swap (the front buffer reads as
// zeros under Xvfb, docs/design.md §8), so the HUD is in the picture.

#include <cstdint>
#include <filesystem>
#include <vector>

#include <glm/vec2.hpp>

namespace gridshadow::viewer {

/// RGB pixels of the default framebuffer's back buffer, `size` pixels, row 0 = TOP row.
[[nodiscard]] std::vector<std::uint8_t> read_back_buffer(glm::ivec2 size);

/// Writes the back buffer as an RGB PNG (atomically). Throws std::runtime_error "path: reason".
void save_screenshot(const std::filesystem::path& path, glm::ivec2 size);

}  // namespace gridshadow::viewer
