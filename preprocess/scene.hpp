#pragma once
// Scenes: one or more meshes placed in a Z-up world, each casting shadows or not, plus an
// optional generated ground plane that receives them. Input is a mesh file (the one caster) or
// a JSON scene file (schema in README.md, "Scene files").

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

#include "grid.hpp"
#include "memory_limit.hpp"
#include "scene_import.hpp"

namespace gridshadow {

enum class UpAxis { y, z };

/// The up axis a file has when nothing says otherwise: y for the formats assimp reads (glTF's
/// convention, and the one assimp turns its other formats into), z for OBJ, OFF, PLY and STL.
[[nodiscard]] UpAxis default_up_axis(const std::filesystem::path& file);

/// How a plain mesh file becomes a scene.
struct MeshSceneOptions {
    /// Unset: default_up_axis() of the file.
    std::optional<UpAxis> up;
    bool ground = true;
    /// Memory the loaded scene may take, all meshes together (load_mesh refuses beyond it).
    std::uint64_t max_memory_bytes = default_memory_limit();
    /// Called with the fraction of the load done (scene formats report as they go).
    std::function<void(double)> progress;
};

/// The ground plane: a square receiver at the casters' lowest point.
struct GroundSpec {
    bool enabled = true;
    /// Half the side of the square, in units of the casters' bounding-box diagonal.
    float size = 1.5f;
    /// World height of the plane; default: the casters' minimum z.
    std::optional<float> height;
    bool caster = false;
};

struct SceneMeshSpec {
    std::filesystem::path file;
    glm::dmat4 world_from_mesh{1.0};
    bool caster = true;
    /// Scene formats with named nodes (assimp's): which of their triangles cast.
    CasterNames names;
};

struct SceneSpec {
    /// The scene file, for messages (empty for a plain mesh input).
    std::string source;
    std::vector<SceneMeshSpec> meshes;
    GroundSpec ground;
    /// Memory the loaded scene may take, all meshes together (not part of the file).
    std::uint64_t max_memory_bytes = default_memory_limit();
    /// Called with the fraction of the load done.
    std::function<void(double)> progress;
};

/// A scene ready for building: its triangles in world space and where they came from.
struct LoadedScene {
    SceneGeometry geometry;
    std::size_t triangles_in = 0;        ///< triangles the mesh files hold
    std::size_t degenerate_removed = 0;  ///< exactly degenerate ones dropped (file or world space)
    std::size_t ground_triangles = 0;    ///< generated, appended after the meshes
    /// Summed over the files assimp imported; `imported` says whether there were any.
    ImportCounts counts;
    bool imported = false;
    glm::vec3 bounds_min{0.0f}, bounds_max{0.0f};  ///< all triangles, world units
};

/// Parses a JSON scene file (strict: unknown keys are errors). Mesh paths are relative to it.
[[nodiscard]] SceneSpec parse_scene_file(const std::filesystem::path& path);

/// Loads every mesh of `spec`, transforms it to world space and adds the ground.
[[nodiscard]] LoadedScene load_scene(const SceneSpec& spec);

/// A scene file (.json) or a mesh file standing on a ground plane. Throws InputError.
[[nodiscard]] LoadedScene load_scene_input(const std::filesystem::path& input,
                                           const MeshSceneOptions& mesh_options);

/// Appends the ground plane of `spec` under the scene's triangles (updates bounds and counts).
void add_ground_plane(LoadedScene& scene, const GroundSpec& spec);

/// Parses "y" or "z", or "auto" (unset: default_up_axis); throws InputError otherwise.
[[nodiscard]] std::optional<UpAxis> parse_up_axis(const std::string& s);

}  // namespace gridshadow
