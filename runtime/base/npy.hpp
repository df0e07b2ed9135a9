#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace gridshadow {

// NumPy .npy format 1.0 (numpy.lib.format): magic "\x93NUMPY", version 1.0, a little-endian
// uint16 header length, then a Python dict literal padded with spaces and ended by '\n' so the
// data starts at a multiple of 64 bytes; data follows in C order, little-endian. Readable with
// numpy.load and by anything that follows the spec.

/// The .npy bytes of `data` (shape `shape`, C order; product of `shape` == data.size(),
/// an empty shape meaning a scalar). dtype '<f4'. Throws std::invalid_argument on a mismatch.
[[nodiscard]] std::vector<std::byte> encode_npy(std::span<const float> data,
                                                const std::vector<std::size_t>& shape);
/// As above, dtype '<i4'.
[[nodiscard]] std::vector<std::byte> encode_npy(std::span<const std::int32_t> data,
                                                const std::vector<std::size_t>& shape);
/// As above, dtype '|u1'.
[[nodiscard]] std::vector<std::byte> encode_npy(std::span<const std::uint8_t> data,
                                                const std::vector<std::size_t>& shape);
/// As above, dtype '<u4'.
[[nodiscard]] std::vector<std::byte> encode_npy(std::span<const std::uint32_t> data,
                                                const std::vector<std::size_t>& shape);

/// Writes encode_npy(data, shape) to `path` atomically (temporary file + rename). Throws
/// std::runtime_error "path: reason" on I/O failure, leaving neither `path` nor a temporary.
void write_npy(const std::filesystem::path& path, std::span<const float> data,
               const std::vector<std::size_t>& shape);
/// As above, dtype '<i4'.
void write_npy(const std::filesystem::path& path, std::span<const std::int32_t> data,
               const std::vector<std::size_t>& shape);
/// As above, dtype '|u1'.
void write_npy(const std::filesystem::path& path, std::span<const std::uint8_t> data,
               const std::vector<std::size_t>& shape);
/// As above, dtype '<u4'.
void write_npy(const std::filesystem::path& path, std::span<const std::uint32_t> data,
               const std::vector<std::size_t>& shape);

}  // namespace gridshadow
