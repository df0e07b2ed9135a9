#pragma once
// Mesh files through OpenMesh (OBJ, OFF, PLY, STL), never trusting its return value alone
// (docs/design.md §8): the file is scanned independently and every face it holds must arrive.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "grid.hpp"
#include "memory_limit.hpp"

namespace gridshadow {

struct LoadedMesh {
    std::vector<Triangle> triangles;     ///< kept triangles, file units, file order
    std::size_t triangles_in = 0;        ///< triangles the file holds (polygons fan-triangulated)
    std::size_t degenerate_removed = 0;  ///< exactly degenerate triangles dropped (counted here)
};

/// Memory planned per triangle while OpenMesh reads a file and the loader copies it out: about
/// 120 bytes measured on a 2.5 M-triangle OBJ, doubled for the STL reader's vertex map and margin.
inline constexpr std::uint64_t kLoadBytesPerTriangle = 256;

/// Loads a mesh; throws InputError("path: reason") for anything it cannot load completely,
/// including a file larger than `max_memory_bytes` or whose triangles would need more
/// (kLoadBytesPerTriangle each) — checked before OpenMesh allocates anything.
[[nodiscard]] LoadedMesh load_mesh(const std::filesystem::path& path,
                                   std::uint64_t max_memory_bytes = default_memory_limit());

}  // namespace gridshadow
