#pragma once
#include <cstddef>
#include <filesystem>
#include <span>
#include <vector>

namespace gridshadow {

/// Writes `bytes` to `path` through a temporary file `path.tmp.<pid>` in the same directory that
/// is fsync'ed and renamed into place, so a crash, a kill or a full disk never leaves a partial
/// `path` behind. Throws InputError("path: reason") on failure, after removing the temporary file.
/// A process killed while writing leaves its temporary file; the next write of the same `path`
/// removes those whose process no longer exists (remove_stale_temporaries).
void write_file_atomically(const std::filesystem::path& path, std::span<const std::byte> bytes);

/// Removes `path.tmp.<pid>` files left by killed writers of `path`: those whose <pid> is not a
/// running process (a live one, or a pid that kill(pid, 0) cannot probe, is left alone). Returns
/// how many it removed. Never throws.
std::size_t remove_stale_temporaries(const std::filesystem::path& path);

/// Checks, before any work, that `path` can be written the way write_file_atomically writes it:
/// its directory exists and is writable, and `path` is not a directory. Throws InputError
/// ("path: reason") otherwise. (Writing can still fail later, e.g. on a full disk.)
void check_output_path(const std::filesystem::path& path);

/// Reads a whole file. Throws InputError("path: reason") if it cannot be opened or read, or if it
/// is larger than `max_bytes`.
[[nodiscard]] std::vector<std::byte> read_file_bytes(const std::filesystem::path& path,
                                                     std::size_t max_bytes);

}  // namespace gridshadow
