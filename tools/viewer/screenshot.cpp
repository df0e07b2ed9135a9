#include "screenshot.hpp"

#include <glad/gl.h>

#include <algorithm>
#include <cstddef>

#include "image_io.hpp"

namespace gridshadow::viewer {

std::vector<std::uint8_t> read_back_buffer(glm::ivec2 size) {
    const auto w = static_cast<std::size_t>(size.x), h = static_cast<std::size_t>(size.y);
    std::vector<std::uint8_t> bottom_up(w * h * 3), top_down(w * h * 3);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    glReadBuffer(GL_BACK);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);  // RGB rows are not 4-byte multiples
    glReadPixels(0, 0, size.x, size.y, GL_RGB, GL_UNSIGNED_BYTE, bottom_up.data());
    const std::size_t row = w * 3;
    for (std::size_t y = 0; y < h; ++y)
        std::copy_n(bottom_up.data() + (h - 1 - y) * row, row, top_down.data() + y * row);
    return top_down;
}

void save_screenshot(const std::filesystem::path& path, glm::ivec2 size) {
    const std::vector<std::uint8_t> pixels = read_back_buffer(size);
    write_png(path, pixels, size.x, size.y, 3);
}

}  // namespace gridshadow::viewer
