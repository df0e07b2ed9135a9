#pragma once
/// \file
/// Building a ShadowGrid from triangles in memory or from a mesh or scene file. Component
/// `gridshadow::preprocess` (CGAL's exact triangle-box test, OpenMesh for files).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>

#include <gridshadow/shadow_grid.hpp>

namespace gridshadow {

/// Triangles in the caller's own buffers, not copied beyond the build.
struct MeshView {
    /// x, y, z per vertex, world units (a multiple of 3 floats).
    std::span<const float> positions;
    /// Three vertex indices per triangle; triangle i (indices 3i .. 3i+2) gets id i.
    std::span<const uint32_t> indices;
    /// Per triangle: non-zero casts shadows. Empty: every triangle casts. Triangles that do
    /// not cast still receive shadows and keep their id.
    std::span<const uint8_t> casters;
};

/// How the grid is built.
struct BuildSettings {
    /// Most triangles a leaf cell should hold; a coarse cell over it gets its own fine sub-grid.
    uint32_t budget = 32;
    /// > 0: a single-level uniform grid of this many cells per axis instead (a baseline).
    int uniform_resolution = 0;
    /// Coarse cells per triangle; unset: the library's default, measured fastest on the bench
    /// scenes (docs/performance.md, "Coarse density 1/64").
    std::optional<double> coarse_density;
    /// One cell listing every caster instead: what Method::brute traces (and shadowmap, which
    /// traces nothing), the baseline without a walk.
    bool single_cell = false;
    /// A BVH over the casters instead (Embree's SAH builder with spatial splits, leaves of up
    /// to 4 triangles): what Method::bvh traces, the peer the grid is measured against. The
    /// ShadowGrid's grid is then one cell; a .gsg written from it keeps only that.
    bool bvh = false;
    /// Memory the load and the build may plan for, bytes; 0: half the physical memory (or of
    /// the cgroup's limit). An input or grid that would need more is refused before allocating.
    uint64_t max_memory_bytes = 0;
    /// Called with the fraction done, from any thread.
    std::function<void(double)> progress;
};

/// Builds the grid over the casters of `mesh`. Throws InputError("mesh: reason") for an index
/// out of range, a non-finite coordinate or one beyond 2^60, sizes that are not multiples of 3,
/// or a caster span of the wrong length; nothing is built then.
[[nodiscard]] ShadowGrid build_shadow_grid(const MeshView& mesh, const BuildSettings& settings = {});

/// How a mesh file becomes a scene (a `.json` scene file says it itself).
struct FileSettings {
    /// The file's up axis is y (true) or z (false), turned into the project's Z-up. Unset: the
    /// format's own — y for glTF and the other formats read through assimp, z for OBJ, OFF, PLY
    /// and STL.
    std::optional<bool> y_up;
    /// A square ground plane under the mesh that receives its shadow (ids after the mesh's).
    bool ground = true;
};

/// Loads a mesh (OBJ, OFF, PLY, STL), a scene (glTF 2.0 `.gltf`/`.glb`, and FBX, COLLADA, 3DS
/// and the other formats assimp reads: the hierarchy's transforms applied, instances expanded,
/// points and lines skipped) or a scene file (`.json`) and builds its grid, as
/// `gridshadow-preprocess` does. Exactly degenerate triangles of a file are dropped, so ids
/// count the file's remaining triangles. Throws InputError("path: reason").
[[nodiscard]] ShadowGrid build_shadow_grid(const std::filesystem::path& input, const FileSettings& file = {},
                                           const BuildSettings& settings = {});

/// The same scene (triangles, ids, casters) with another grid: another budget, a uniform grid,
/// one cell. Throws InputError("mesh: reason") for settings out of range.
[[nodiscard]] ShadowGrid rebuild_shadow_grid(const ShadowGrid& grid, const BuildSettings& settings);

}  // namespace gridshadow
