#include "loop_cap.hpp"

#include <algorithm>
#include <functional>
#include <span>
#include <vector>

namespace gridshadow {
namespace {

// The k largest of v (all of them if there are fewer), in no order; reorders v.
std::span<const uint64_t> top(std::vector<uint64_t>& v, std::size_t k) {
    k = std::min(k, v.size());
    if (k > 0 && k < v.size())
        std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k - 1), v.end(), std::greater<>());
    return {v.data(), k};
}

}  // namespace

WalkLoopBound walk_loop_bound(const TwoLevelGrid& g) {
    WalkLoopBound b;
    const glm::ivec3 r = g.coarse.resolution;
    const std::size_t coarse = g.coarse_cell_count();
    if (coarse == 1 && g.subgrids.empty()) {
        // One loop over the one list, entered once.
        b.per_pixel = b.per_group = (g.cells.empty() ? 0u : g.cells[0].count) + 1u;
        return b;
    }
    // Per coarse cell: its coarse iteration, its triangle loop's entries and iterations, and
    // with a sub-grid the fine walk (every fine step, every fine list along it).
    std::vector<uint64_t> cost(coarse), fine_counts;
    for (std::size_t i = 0; i < coarse; ++i) {
        const CellRecord& c = g.cells[i];
        if ((c.count & kSubgridFlag) == 0) {
            cost[i] = uint64_t{c.count} + 5u;  // coarse step and the entries of the four inner loops
            continue;
        }
        const SubgridRecord& s = g.subgrids[c.begin];
        const glm::ivec3 fr = unpack_subgrid_resolution(s.resolution_packed);
        const uint64_t fine_steps = static_cast<uint64_t>(fr.x + fr.y + fr.z + 3);
        const std::size_t n = static_cast<std::size_t>(fr.x) * fr.y * fr.z;
        // A segment crosses at most fine_steps fine cells: at most the longest fine_steps lists.
        fine_counts.resize(n);
        for (std::size_t k = 0; k < n; ++k) fine_counts[k] = g.cells[s.cells_begin + k].count;
        uint64_t lists = 0;
        for (uint64_t v : top(fine_counts, static_cast<std::size_t>(fine_steps))) lists += v;
        // Passes of the cell loop (the shared list, then one per fine cell with triangles), each
        // entering the triangle loop and the fine-step loop once.
        cost[i] = 5u + s.shared_count + lists + 3u * (fine_steps + 1u) + fine_steps;
    }
    // A segment visits at most nx + ny + nz + 3 coarse cells: at most the costliest that many.
    uint64_t sum = 0, costliest = 0;
    for (uint64_t v : top(cost, static_cast<std::size_t>(r.x + r.y + r.z + 3))) {
        sum += v;
        costliest = std::max(costliest, v);
    }
    b.per_pixel = sum + 1u;
    // In lockstep each coarse step iterates as long as its costliest pixel; the empty-cell loop
    // may take each pixel's empty cells in steps of their own.
    const uint64_t coarse_steps = static_cast<uint64_t>(r.x + r.y + r.z + 3);
    const uint64_t lockstep = coarse_steps * costliest + kShaderGroupPixels * coarse_steps + 1u;
    b.per_group = std::min<uint64_t>(kShaderGroupPixels * b.per_pixel, lockstep);
    return b;
}

int resume_passes_needed(const WalkLoopBound& bound, int cap, bool per_pixel) {
    const uint64_t worst = per_pixel ? bound.per_pixel : bound.per_group;
    if (cap <= 0 || worst < static_cast<uint64_t>(cap)) return 0;
    const uint64_t work = per_pixel ? bound.per_pixel : kShaderGroupPixels * bound.per_pixel;
    const uint64_t progress = std::max<uint64_t>(1u, static_cast<uint64_t>(cap) / 5u);
    return static_cast<int>(std::min<uint64_t>(kMaxResumePasses, (work + progress - 1) / progress + 1));
}

}  // namespace gridshadow
