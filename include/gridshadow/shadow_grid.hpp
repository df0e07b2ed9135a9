#pragma once
/// \file
/// A preprocessed scene: its triangles and the adaptive two-level grid over the casters, as a
/// `.gsg` file holds them. Component `gridshadow::runtime` (no GL, no CGAL); building one is
/// `gridshadow::preprocess` (<gridshadow/build.hpp>).

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>

#include <cstdint>

#include <glm/vec3.hpp>

#include <gridshadow/view.hpp>

namespace gridshadow {

struct GridScene;

/// Where a scene's triangles came from, for the scene formats read through assimp (glTF, FBX,
/// COLLADA, ...): the statistics' `meshes`, `nodes`, `instances_expanded`, `primitives_skipped`.
struct SceneCounts {
    std::size_t meshes = 0;              ///< meshes of the file (one per primitive type)
    std::size_t nodes = 0;               ///< nodes of its hierarchy
    std::size_t instances_expanded = 0;  ///< mesh placements beyond each mesh's first
    std::size_t primitives_skipped = 0;  ///< points and line segments, which cast and receive nothing
};

/// An immutable grid over a scene's casters. Copies share the data.
///
/// **Triangle ids are the caller's**: triangle i of the scene is the i-th triangle of the index
/// buffer it was built from (every triangle keeps its id; degenerate ones and non-casters are
/// simply never listed in a cell). The id a shadow ray excludes is therefore the caller's
/// `gl_PrimitiveID` plus the draw's first triangle in that buffer.
class ShadowGrid {
public:
    /// Reads and validates a `.gsg` file. Throws InputError("path: reason").
    [[nodiscard]] static ShadowGrid load(const std::filesystem::path& path);
    /// Writes the grid as a `.gsg` file, atomically (a temporary file, then a rename). Throws
    /// InputError("path: reason").
    void save(const std::filesystem::path& path) const;

    /// Triangles of the scene: ids are 0 .. triangle_count() - 1.
    [[nodiscard]] std::size_t triangle_count() const;
    /// Triangles that cast shadows (listed in the grid).
    [[nodiscard]] std::size_t caster_count() const;
    /// Bounds of every triangle, world units (what view_radius needs).
    [[nodiscard]] Bounds bounds() const;
    /// Bounds of the casters (what frame_camera and default_light frame).
    [[nodiscard]] Bounds caster_bounds() const;
    /// The triangle budget the grid was built for (a uniform grid records it too, informatively);
    /// 0 for a one-cell grid.
    [[nodiscard]] uint32_t budget() const;
    /// Cells per axis of the coarse level.
    [[nodiscard]] glm::ivec3 coarse_resolution() const;
    /// Coarse cells over the budget that hold a fine sub-grid of their own.
    [[nodiscard]] std::size_t subgrid_count() const;
    /// Seconds building the grid took (the exact assignment; not loading a file): 0 for a grid
    /// read from a `.gsg`.
    [[nodiscard]] double build_seconds() const { return build_seconds_; }
    /// The import's counts where the scene came from a scene format; none for a mesh file, a
    /// mesh in memory or a `.gsg` (which does not keep them).
    [[nodiscard]] const std::optional<SceneCounts>& scene_counts() const { return counts_; }

    /// The CPU reference walk (the shader's walk, float for float): true where a caster other
    /// than `exclude_id` meets origin + t * dir for some t in (0, t_max). A point light at L is
    /// dir = L - origin, t_max = 1; a directional light is dir = towards the light, t_max = 3e38.
    [[nodiscard]] bool occluded(glm::vec3 origin, glm::vec3 dir, float t_max, int exclude_id) const;

    /// The library's own view of the data (internal headers), for its tools.
    [[nodiscard]] const GridScene& data() const { return *data_; }
    /// Wraps data built by the library (build_shadow_grid, load).
    explicit ShadowGrid(std::shared_ptr<const GridScene> data, double build_seconds = 0.0,
                        std::optional<SceneCounts> counts = std::nullopt);

private:
    std::shared_ptr<const GridScene> data_;
    double build_seconds_ = 0.0;
    std::optional<SceneCounts> counts_;
};

}  // namespace gridshadow
