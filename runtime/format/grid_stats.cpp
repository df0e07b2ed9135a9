#include "grid_stats.hpp"

#include <algorithm>
#include <bit>

#include <fmt/format.h>

namespace gridshadow {

GridStats compute_grid_stats(const TwoLevelGrid& grid, uint32_t budget) {
    GridStats st;
    st.coarse_resolution = grid.coarse.resolution;
    st.coarse_cells = grid.coarse_cell_count();
    st.subgrids = grid.subgrids.size();
    st.fine_cells = grid.cells.size() - st.coarse_cells;
    st.references = grid.references.size();
    st.cells_bytes = grid.cells.size() * sizeof(CellRecord);
    st.subgrids_bytes = grid.subgrids.size() * sizeof(SubgridRecord);
    st.references_bytes = grid.references.size() * sizeof(uint32_t);
    uint64_t sum = 0;
    std::size_t nonempty = 0;
    st.tris_min = UINT32_MAX;
    for (const CellRecord& c : grid.cells) {
        if (c.count & kSubgridFlag) continue;
        ++st.voxels;
        const std::size_t bucket = c.count == 0 ? 0 : static_cast<std::size_t>(std::bit_width(c.count));
        if (st.histogram.size() <= bucket) st.histogram.resize(bucket + 1, 0);
        ++st.histogram[bucket];
        if (c.count == 0) {
            ++st.empty_voxels;
            continue;
        }
        ++nonempty;
        sum += c.count;
        st.tris_min = std::min(st.tris_min, c.count);
        st.tris_max = std::max(st.tris_max, c.count);
        if (c.count > budget) ++st.voxels_over_budget;
    }
    if (nonempty == 0) st.tris_min = 0;
    st.tris_mean = nonempty ? static_cast<double>(sum) / static_cast<double>(nonempty) : 0.0;
    st.tris_mean_all = st.voxels ? static_cast<double>(sum) / static_cast<double>(st.voxels) : 0.0;
    return st;
}

std::string histogram_bucket_label(std::size_t k) {
    if (k == 0) return "0";
    const uint64_t lo = uint64_t{1} << (k - 1), hi = (uint64_t{1} << k) - 1;
    return lo == hi ? fmt::format("{}", lo) : fmt::format("{}-{}", lo, hi);
}

}  // namespace gridshadow
