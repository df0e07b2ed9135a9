#pragma once
#include <cstddef>
#include <filesystem>
#include <span>
#include <vector>

namespace gridshadow {

/// Writes `bytes` to `path` through a temporary file in the same directory that is fsync'ed and
/// renamed into place, so a crash, a kill or a full disk never leaves a partial `path` behind.
/// Throws InputError("path: reason") on failure, after removing the temporary file.
void write_file_atomically(const std::filesystem::path& path, std::span<const std::byte> bytes);

/// Reads a whole file. Throws InputError("path: reason") if it cannot be opened or read, or if it
/// is larger than `max_bytes`.
[[nodiscard]] std::vector<std::byte> read_file_bytes(const std::filesystem::path& path,
                                                     std::size_t max_bytes);

}  // namespace gridshadow
