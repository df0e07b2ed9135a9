#pragma once
// The .gsg file (docs/design.md §4). Layout, all little-endian:
//
//   bytes 0-7    magic "GSGRID\r\n"
//   u32          format version (kGridFileVersion)
//   u32          header field bytes that follow (kHeaderFieldBytes)
//   header       u64 triangles, u64 casters, f32 origin[3], f32 cell_size[3], i32 resolution[3],
//                f32 delta, u32 budget, u64 cells, u64 subgrids, u64 references
//   u32          section count (5)
//   5 x entry    char name[16], u64 offset, u64 size, u32 crc32 of the section's bytes
//   u32          crc32 of every byte above
//   sections     triangles (T x 9 f32), casters (T u8), cells (C x 2 u32),
//                subgrids (S x 12 u32, SubgridRecord field order), references (R u32)
//
// Sections follow each other without gaps and the file ends at the last one, so every byte is
// covered by a checksum: flipping any byte makes the reader refuse the file.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "grid.hpp"

namespace gridshadow {

/// Version 2 (2026-12): sub-grids cover a tight box and carry a shared list (SubgridRecord
/// grew from 8 to 12 words). Version 1 files are refused with a message to rebuild them.
inline constexpr uint32_t kGridFileVersion = 2;
/// Largest .gsg the reader accepts (a cap with a message rather than an out-of-memory kill).
inline constexpr std::size_t kMaxGridFileBytes = std::size_t{8} << 30;

/// Serializes `gs` to .gsg bytes.
[[nodiscard]] std::vector<std::byte> serialize_grid_scene(const GridScene& gs);

/// Parses and validates .gsg bytes; `name` prefixes error messages. Throws InputError.
[[nodiscard]] GridScene parse_grid_scene(std::span<const std::byte> bytes, const std::string& name);

/// Writes `gs` atomically (temporary file + rename); returns the bytes written. Throws InputError.
std::size_t write_grid_file(const std::filesystem::path& path, const GridScene& gs);

/// Reads and validates a .gsg file. Throws InputError("path: reason").
[[nodiscard]] GridScene read_grid_file(const std::filesystem::path& path);

/// Checks every count, offset and index against the others, so that nothing the shader reads
/// can be out of range. Returns an empty string when valid, else the first problem found.
[[nodiscard]] std::string validate_grid_scene(const GridScene& gs);

}  // namespace gridshadow
