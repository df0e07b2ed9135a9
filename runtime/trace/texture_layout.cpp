#include "texture_layout.hpp"

#include <algorithm>
#include <bit>

#include <fmt/format.h>

#include "error.hpp"

namespace gridshadow {

TextureLimits TextureLimits::capped(int n) const {
    TextureLimits l = *this;
    l.max_size = std::min(max_size, n);
    l.max_buffer_texels = std::min<int64_t>(max_buffer_texels, int64_t{n} * n);
    return l;
}

TextureLayout choose_texture_layout(int64_t texels, const TextureLimits& limits, const std::string& what) {
    TextureLayout l;
    l.texels = std::max<int64_t>(texels, 1);
    if (l.texels <= limits.max_buffer_texels) return l;
    // Power-of-two sides turn the index split into shifts and masks, identical on both sides.
    l.storage = TextureStorage::array2d;
    l.x_bits = std::bit_width(static_cast<uint32_t>(std::max(limits.max_size, 1))) - 1;
    const int64_t rows = (l.texels + l.width() - 1) / l.width();
    const int max_y_bits = l.x_bits;  // square pages at most
    l.y_bits = std::min<int>(max_y_bits, std::bit_width(static_cast<uint64_t>(rows - 1)));
    const int64_t per_layer = int64_t{l.width()} * l.height();
    const int64_t layers = (l.texels + per_layer - 1) / per_layer;
    if (layers > limits.max_layers || l.texels > int64_t{INT32_MAX})
        throw TextureLimitError(fmt::format(
            "{}: {} texels do not fit the GL limits (buffer {} texels; 2D array {}x{} x {} layers = "
            "{} texels)",
            what, l.texels, limits.max_buffer_texels, l.width(), l.width(), limits.max_layers,
            int64_t{l.width()} * l.width() * limits.max_layers));
    l.layers = static_cast<int>(layers);
    return l;
}

std::string glsl_layout_defines(const std::string& name, const TextureLayout& l) {
    return fmt::format("#define GS_{0}_BUFFER {1}\n#define GS_{0}_XBITS {2}\n#define GS_{0}_YBITS {3}\n",
                       name, l.storage == TextureStorage::buffer ? 1 : 0, l.x_bits, l.y_bits);
}

}  // namespace gridshadow
