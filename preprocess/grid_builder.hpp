#pragma once
// Builds the adaptive two-level grid (docs/design.md §3) over the caster triangles of a scene.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "grid.hpp"
#include "memory_limit.hpp"
#include "voxelize.hpp"

namespace gridshadow {

/// A scene whose casters all fit the budget is one coarse cell; that cell still gets a sub-grid
/// unless it holds at most this many casters. Testing every caster per ray costs more than a
/// walk from a cube's 12 triangles on (measured: docs/performance.md).
inline constexpr uint32_t kOneCellMaxCasters = 8;

struct BuildOptions {
    /// Most triangles a leaf voxel should hold (>= 1).
    uint32_t budget = 32;
    /// > 0: a single-level uniform grid with this many cells per axis, no sub-grids.
    int uniform_resolution = 0;
    /// Coarse cells per triangle. Kalojanov et al. 2011 use 1/16 on GPUs; on llvmpipe a coarse
    /// step costs about as much as a fine one and sub-grids hug their triangles, so fewer,
    /// larger coarse cells do: no other density of the bench's sweep is faster beyond the noise
    /// (docs/performance.md, "Coarse density 1/64").
    double coarse_density = 1.0 / 64.0;
    /// Initial fine cells per triangle of an over-budget cell; refined until the budget is met.
    double fine_density = 1.0;
    /// Non-zero components force the coarse resolution.
    glm::ivec3 coarse_resolution{0};
    int max_coarse_resolution = 256;
    /// Resolution cap per axis of a sub-grid: cells that still exceed the budget there are the
    /// ones subdivision cannot help (many triangles through one point) and are reported.
    int max_fine_resolution = 32;
    /// Memory cap of a sub-grid: at most this many fine cells per triangle it holds.
    double max_fine_cells_per_triangle = 256.0;
    /// Smallest fine cell, in margins δ per axis: every triangle is listed in each cell its box
    /// widened by δ meets, so cells much smaller than δ (a scene far from the origin, where δ is
    /// ulps of 10^5 or 10^6) list the same triangles as their neighbours, cost references
    /// without shortening any list, and multiply the grid's memory.
    double min_fine_cell_margins = 1.0;
    /// Linear growth of a sub-grid's resolution per refinement step.
    double refine_factor = 1.5;
    AssignOptions assign;
    /// true: a refinement step that gets refined away is decided from the exact lists of its
    /// fullest cells alone (those with more candidates than the budget), and only the step the
    /// refinement stops at is assigned in full. false: every step is assigned in full (the
    /// reference the tests compare the probe against: the same grid, built slower).
    bool probe_refinement = true;
    /// Fill in TwoLevelGrid::empty_reach (empty_reach_where_it_pays), which the walk needs and a
    /// .gsg file does not carry (its reader computes it): off for a grid that is only written.
    bool empty_reach = true;
    /// Scales the margin delta the cell boxes are enlarged by (grid_margin). Tests only: 0 builds
    /// the grid without margins, the variant the arithmetic-error tests must catch.
    float margin_scale = 1.0f;
    /// Memory the build may plan for, bytes: the scene, the coarse cells and every candidate
    /// triangle-cell pair are counted before anything is allocated, the sub-grids as they are
    /// built; beyond it build_grid throws MemoryLimitError.
    uint64_t max_memory_bytes = default_memory_limit();
    /// Called with the fraction done, from any thread, possibly concurrently.
    std::function<void(double)> progress;
};

/// A leaf voxel left over the budget, and why.
struct OverBudgetCell {
    glm::ivec3 coarse_cell{0};
    int subgrid = -1;          ///< -1: a coarse leaf (uniform grid)
    glm::ivec3 fine_cell{0};
    uint32_t triangles = 0;
    glm::vec3 box_min{0.0f}, box_max{0.0f};
    /// Most triangles of this voxel that share one vertex position, and that position.
    uint32_t shared_vertex_triangles = 0;
    glm::vec3 shared_vertex{0.0f};
    std::string reason;
};

/// Why the refinement of a sub-grid stopped.
enum class SubgridStop : uint8_t {
    budget_met,      ///< every fine voxel within budget
    point_singular,  ///< every over-budget voxel's triangles share one point
    resolution_cap,  ///< max_fine_resolution reached on every axis
    memory_cap,      ///< one more step would exceed max_fine_cells_per_triangle
    margin_cap,      ///< cells as small as min_fine_cell_margins margins on every axis
};

struct BuildReport {
    /// Per sub-grid, in sub-grid order.
    std::vector<SubgridStop> subgrid_stops;
    AssignCounters coarse_counters, fine_counters;
    double seconds = 0.0;
    /// Where `seconds` went: the coarse level (bounds, plan, assignment), the sub-grids (in
    /// parallel), and the serial assembly of cells and references.
    double coarse_seconds = 0.0, subgrid_seconds = 0.0, assembly_seconds = 0.0;
    /// Sub-grids refined up to the resolution, memory or margin cap, still holding an over-budget
    /// voxel.
    std::size_t subgrids_at_cap = 0;
    /// Sub-grids stopped early because every over-budget voxel's triangles share one point.
    std::size_t subgrids_point_singular = 0;
    std::size_t refinement_steps = 0;
    /// Of those, the steps decided by the probe of their fullest cells without a full assignment.
    std::size_t probed_steps = 0;
    std::size_t over_budget_voxels = 0;
    /// The worst few over-budget voxels, most triangles first.
    std::vector<OverBudgetCell> worst;
};

/// Margin delta for a grid over `lo`..`hi` (world units): well above the float error of the
/// shader's DDA positions, which grows with the coordinates' magnitude and the segment length.
[[nodiscard]] float grid_margin(glm::vec3 lo, glm::vec3 hi);


/// Cells per axis for `n` triangles at `density` cells per triangle in a box of `extent`:
/// res = extent * cbrt(density * n / volume), axes that would get < 1 cell fixed at 1 first.
[[nodiscard]] glm::ivec3 density_resolution(glm::vec3 extent, double n, double density, int max_res);

/// Builds the grid over the triangles flagged as casters.
[[nodiscard]] TwoLevelGrid build_grid(const SceneGeometry& scene, const BuildOptions& opt,
                                      BuildReport& report);

}  // namespace gridshadow
