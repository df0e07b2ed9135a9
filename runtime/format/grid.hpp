#pragma once
// The two-level grid as both the CPU builder and the GPU read it. Every struct the GPU reads has a
// byte comment per field and a static_assert on its size; the packer copies these arrays into
// textures verbatim (docs/design.md §5), so this file is the single definition of the CPU<->GPU
// layout.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include <gridshadow/view.hpp>

#include "bvh.hpp"

namespace gridshadow {

/// One triangle: 3 vertex positions, world units.
using Triangle = std::array<glm::vec3, 3>;

/// Set in CellRecord::count when the cell points to a fine sub-grid.
inline constexpr uint32_t kSubgridFlag = 0x80000000u;

/// One grid cell, coarse or fine: one RG32UI texel.
struct CellRecord {
    uint32_t begin;  ///< bytes 0-3: first index into `references` (leaf), or a sub-grid index
    uint32_t count;  ///< bytes 4-7: reference count (leaf), or kSubgridFlag (begin = sub-grid)
};
static_assert(sizeof(CellRecord) == 8);
static_assert(offsetof(CellRecord, count) == 4);

/// Bits per axis of SubgridRecord::resolution_packed: fine resolution is 1..1023 per axis.
inline constexpr uint32_t kSubgridResBits = 10;
inline constexpr int kMaxSubgridRes = (1 << kSubgridResBits) - 1;

/// Header of one fine sub-grid: three RGBA32UI texels. Floats travel as their bit patterns so
/// the shader sees exactly the values the CPU used for the cell boxes.
///
/// The fine cells tile a box inside the coarse cell that holds the cell's triangles (not the
/// whole cell): a teapot in one corner of a large cell gets fine cells the size of its own
/// detail. Triangles that span the cell (a ground plane, a wall) would stretch that box over
/// the whole cell and sit in a whole layer of fine cells; they are listed once instead, in the
/// shared list every ray crossing the coarse cell tests.
struct SubgridRecord {
    glm::vec3 origin;            ///< bytes 0-11: min corner of fine cell (0,0,0), world units
    uint32_t cells_begin;        ///< bytes 12-15: index into `cells` of fine cell (0,0,0)
    glm::vec3 cell_size;         ///< bytes 16-27: fine cell extent per axis, world units
    uint32_t resolution_packed;  ///< bytes 28-31: rx | ry << 10 | rz << 20, each 1..1023
    uint32_t shared_begin;       ///< bytes 32-35: first index into `references` of the shared list
    uint32_t shared_count;       ///< bytes 36-39: triangles tested by every ray in the coarse cell
    uint32_t unused[2];          ///< bytes 40-47: zero (fills the third texel)
};
static_assert(sizeof(SubgridRecord) == 48);
static_assert(offsetof(SubgridRecord, cells_begin) == 12);
static_assert(offsetof(SubgridRecord, cell_size) == 16);
static_assert(offsetof(SubgridRecord, resolution_packed) == 28);
static_assert(offsetof(SubgridRecord, shared_begin) == 32);
static_assert(offsetof(SubgridRecord, shared_count) == 36);

/// A regular grid: cell (i,j,k) spans [origin + ijk * cell_size, origin + (ijk+1) * cell_size].
struct GridLevel {
    glm::vec3 origin{0.0f};     ///< min corner, world units
    glm::vec3 cell_size{1.0f};  ///< cell extent per axis, world units
    glm::ivec3 resolution{1};   ///< cells per axis, >= 1
};

/// A cluster of a list (list_clusters.hpp): `size` references from `first`, within `box`.
struct ListCluster {
    uint32_t first = 0;
    uint32_t size = 0;
    Bounds box;
};

/// Adaptive two-level grid over the caster triangles of a scene.
struct TwoLevelGrid {
    GridLevel coarse;
    /// Fine cell boxes are enlarged by delta, coarse ones by 2 delta (world units), before the
    /// exact overlap test (docs/design.md §2 C1).
    float delta = 0.0f;
    /// Triangle budget per voxel the grid was built for (informative; 0 = unbudgeted).
    uint32_t budget = 0;
    /// #coarse cells (x fastest, then y, then z), followed by the fine cells of each sub-grid.
    std::vector<CellRecord> cells;
    std::vector<SubgridRecord> subgrids;
    /// Global triangle ids, grouped per leaf cell and per sub-grid shared list.
    std::vector<uint32_t> references;
    /// Derived from `cells`, never stored in a file: per cell, how far the walk may jump through
    /// empty space (empty_reach.hpp). Filled in by build_grid and the .gsg reader where jumps
    /// pay (empty_reach_where_it_pays); empty otherwise, and the walk steps cell by cell.
    std::vector<uint8_t> empty_reach;
    /// Per reference (cluster_lists, list_clusters.hpp): the size of the cluster of neighbouring
    /// triangles that starts there, whose box the walk tests before them; 0 inside a cluster and
    /// in short lists. Empty: no clusters (a grid of one cell). Filled in by build_grid and the
    /// .gsg reader; the order of the references it implies is the one a .gsg stores.
    std::vector<uint8_t> cluster;
    /// The clusters in the order of their first reference, with their boxes.
    std::vector<ListCluster> clusters;

    [[nodiscard]] std::size_t coarse_cell_count() const;
};

/// All triangles of a scene (casters and receivers) in id order, and which of them cast shadows.
struct SceneGeometry {
    std::vector<Triangle> triangles;  ///< #T triangles, world units
    std::vector<uint8_t> caster;      ///< #T flags, 1 = casts shadows (is in the grid)
    /// Optional shading a scene format brings, for the colour only (never for shadows) and not
    /// part of a .gsg: 3 #T unit corner normals ((0, 0, 0) where the file had none: computed,
    /// smooth_normals.hpp) and #T linear RGB base colours. Empty: all computed, the default albedo.
    std::vector<glm::vec3> corner_normals;
    std::vector<glm::vec3> base_color;
};

/// The frame's colours where a scene brings none: the meshes and the generated ground
/// (shade.frag receives them as GS_DEFAULT_ALBEDO and GS_GROUND_ALBEDO).
inline constexpr glm::vec3 kDefaultAlbedo{0.85f, 0.55f, 0.32f};
inline constexpr glm::vec3 kGroundAlbedo{0.78f, 0.80f, 0.83f};

/// Largest |coordinate| of a triangle vertex, world units: 2^60. The grid margin, the scene's
/// diagonal and the watertight test's products of coordinate differences must stay finite in
/// float (a diagonal beyond ~1.8e19 overflows), so scenes reaching further are refused.
inline constexpr float kMaxCoordinate = 0x1p60f;

/// What a .gsg file holds: the scene to draw and the grid to trace. A scene built for the BVH
/// peer (BuildSettings::bvh) carries its BVH too, which Method::bvh traces; `grid` is then the
/// one cell listing every caster. The BVH is never stored in a .gsg (it is rebuilt in a second).
struct GridScene {
    SceneGeometry scene;
    TwoLevelGrid grid;
    Bvh bvh;
};

/// A grid of one cell listing every caster: what Method::brute traces (a plain loop, no walk).
[[nodiscard]] TwoLevelGrid single_cell_grid(const SceneGeometry& scene);

/// Bounds of the casters (of every triangle where none casts), world units.
[[nodiscard]] Bounds caster_bounds(const SceneGeometry& scene);

/// Margin of the coarse level: twice the fine margin, so that every enlarged fine box (whose far
/// planes may round an ulp past the coarse cell's) lies inside its coarse cell's enlarged box and
/// the coarse list is a superset of every fine list.
[[nodiscard]] inline float coarse_margin(float delta) { return 2.0f * delta; }

/// Linear index of cell (i, j, k) in a grid of resolution `res`, x fastest.
[[nodiscard]] inline std::size_t cell_linear_index(glm::ivec3 res, glm::ivec3 ijk) {
    return static_cast<std::size_t>(ijk.x) +
           static_cast<std::size_t>(res.x) *
               (static_cast<std::size_t>(ijk.y) +
                static_cast<std::size_t>(res.y) * static_cast<std::size_t>(ijk.z));
}

/// Min corner of cell `ijk`: the one float expression the shader also evaluates (`precise`).
[[nodiscard]] glm::vec3 cell_min_corner(const GridLevel& level, glm::ivec3 ijk);

/// Whether some triangle (caster or receiver) has a vertex outside the coarse grid box. Only
/// then can a shadow ray from a surface point miss the box, so only then does a pass that sorts
/// out such rays before tracing have anything to skip.
[[nodiscard]] bool geometry_beyond_grid(const GridScene& gs);

[[nodiscard]] uint32_t pack_subgrid_resolution(glm::ivec3 res);
[[nodiscard]] glm::ivec3 unpack_subgrid_resolution(uint32_t packed);

/// The fine level of sub-grid `s` as a GridLevel.
[[nodiscard]] GridLevel subgrid_level(const SubgridRecord& s);

}  // namespace gridshadow
