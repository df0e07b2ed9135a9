#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "grid.hpp"

namespace gridshadow {

/// Occupancy statistics of a built grid (what users ask for first, docs/design.md §3).
struct GridStats {
    glm::ivec3 coarse_resolution{1};
    std::size_t coarse_cells = 0;
    std::size_t subgrids = 0;
    std::size_t fine_cells = 0;
    /// Leaf voxels: coarse cells without a sub-grid plus all fine cells.
    std::size_t voxels = 0;
    std::size_t empty_voxels = 0;
    std::size_t references = 0;
    /// Triangles per voxel over non-empty leaf voxels (0 when there are none).
    uint32_t tris_min = 0;
    uint32_t tris_max = 0;
    double tris_mean = 0.0;
    /// Mean over every leaf voxel, empty ones included (the original experiment's figure).
    double tris_mean_all = 0.0;
    /// Leaf voxels holding more triangles than the budget.
    std::size_t voxels_over_budget = 0;
    /// histogram[k] = leaf voxels with a count in [2^(k-1), 2^k), histogram[0] = empty voxels.
    std::vector<std::size_t> histogram;
    std::size_t cells_bytes = 0, subgrids_bytes = 0, references_bytes = 0;
};

/// Statistics of `grid`; `budget` decides what counts as over budget.
[[nodiscard]] GridStats compute_grid_stats(const TwoLevelGrid& grid, uint32_t budget);

/// Label of histogram bucket k, e.g. "0", "1", "2-3", "4-7".
[[nodiscard]] std::string histogram_bucket_label(std::size_t k);

}  // namespace gridshadow
