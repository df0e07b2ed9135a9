#pragma once
// Mesh files through OpenMesh (OBJ, OFF, PLY, STL), never trusting its return value alone
// (DESIGN §8): the file is scanned independently and every face it holds must arrive.

#include <cstddef>
#include <filesystem>
#include <vector>

#include "grid.hpp"

namespace gridshadow {

struct LoadedMesh {
    std::vector<Triangle> triangles;     ///< kept triangles, file units, file order
    std::size_t triangles_in = 0;        ///< triangles the file holds (polygons fan-triangulated)
    std::size_t degenerate_removed = 0;  ///< exactly degenerate triangles dropped (counted here)
};

/// Loads a mesh; throws InputError("path: reason") for anything it cannot load completely.
[[nodiscard]] LoadedMesh load_mesh(const std::filesystem::path& path);

}  // namespace gridshadow
