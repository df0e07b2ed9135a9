#include "image_io.hpp"

#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <stb_image_write.h>

#include "atomic_file.hpp"

namespace gridshadow {
namespace {

void append_to_vector(void* context, void* data, int size) {
    auto& out = *static_cast<std::vector<std::byte>*>(context);
    const std::size_t old_size = out.size();
    out.resize(old_size + static_cast<std::size_t>(size));
    std::memcpy(out.data() + old_size, data, static_cast<std::size_t>(size));
}

}  // namespace

void write_png(const std::filesystem::path& path, std::span<const std::uint8_t> pixels, int width,
               int height, int channels) {
    if (width <= 0 || height <= 0 || channels < 1 || channels > 4)
        throw std::invalid_argument(fmt::format("{}: invalid PNG size {}x{}x{}", path.string(),
                                                width, height, channels));
    const std::size_t expected = static_cast<std::size_t>(width) *
                                 static_cast<std::size_t>(height) *
                                 static_cast<std::size_t>(channels);
    if (pixels.size() != expected)
        throw std::invalid_argument(fmt::format("{}: {}x{}x{} PNG needs {} bytes, got {}",
                                                path.string(), width, height, channels, expected,
                                                pixels.size()));
    // Encode in memory so the file itself goes through the atomic writer.
    std::vector<std::byte> encoded;
    if (stbi_write_png_to_func(append_to_vector, &encoded, width, height, channels, pixels.data(),
                               width * channels) == 0)
        throw std::runtime_error(fmt::format("{}: PNG encoding failed", path.string()));
    write_file_atomically(path, encoded);
}

}  // namespace gridshadow
