#pragma once
#include <cstdint>
#include <filesystem>
#include <span>

namespace gridshadow {

/// Writes an 8-bit PNG atomically (temporary file + rename). `pixels`: height rows of width
/// pixels of `channels` bytes each (1 gray, 2 gray+alpha, 3 RGB, 4 RGBA), row 0 = TOP image row,
/// no padding. Throws std::invalid_argument on a size mismatch and std::runtime_error
/// "path: reason" on I/O failure, leaving neither `path` nor a temporary.
void write_png(const std::filesystem::path& path, std::span<const std::uint8_t> pixels, int width,
               int height, int channels);

}  // namespace gridshadow
