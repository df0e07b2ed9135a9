#pragma once
// Scene files through assimp: glTF 2.0 (.gltf, .glb) and every other format assimp reads that
// carries triangles (FBX, COLLADA, 3DS, ...). OBJ, OFF, PLY and STL stay on OpenMesh's path
// (mesh_loader.hpp) with its independent scan; glTF gets one of its own first (gltf_scan.hpp).
// The node hierarchy's transforms are applied and instanced meshes expanded, in the file's
// units and up axis (the scene's transform turns it Z-up).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <gridshadow/shadow_grid.hpp>  // SceneCounts

#include "grid.hpp"

namespace gridshadow {

/// Which triangles of an imported scene cast, by node or mesh name: with `casters`, only the
/// triangles of nodes (with their subtrees) and meshes so named; with `receivers`, all but those.
/// Every name must match a node or a mesh of the file.
struct CasterNames {
    std::vector<std::string> casters;
    std::vector<std::string> receivers;
};

/// Where an imported scene's triangles came from (the statistics' keys of docs/cli.md).
using ImportCounts = SceneCounts;

struct ImportedScene {
    std::vector<Triangle> triangles;  ///< kept triangles, file units, the hierarchy applied
    std::vector<uint8_t> caster;      ///< per kept triangle
    /// Per kept triangle's corner: the file's normal with the hierarchy applied, (0, 0, 0) where
    /// the mesh has none; per kept triangle: its material's base colour (glTF baseColorFactor,
    /// else the diffuse colour, else the default albedo).
    std::vector<glm::vec3> corner_normals;
    std::vector<glm::vec3> base_color;
    std::size_t triangles_in = 0;     ///< triangles the placed meshes hold
    std::size_t degenerate_removed = 0;
    ImportCounts counts;
};

/// Whether `path` goes through assimp: an extension assimp reads that is not one of OpenMesh's.
[[nodiscard]] bool is_assimp_path(const std::filesystem::path& path);

/// Imports `path`; throws InputError("path: reason") where assimp or the scan refuses it, a
/// vertex is not finite, an index is out of range, a name of `names` matches nothing, or no
/// triangle is left; MemoryLimitError where it would need more than `max_memory_bytes`.
/// `progress` (optional) is called with the fraction done: the scan, assimp's read, the walk.
[[nodiscard]] ImportedScene import_scene_file(const std::filesystem::path& path, std::uint64_t max_memory_bytes,
                                              const CasterNames& names = {},
                                              const std::function<void(double)>& progress = {});

}  // namespace gridshadow
