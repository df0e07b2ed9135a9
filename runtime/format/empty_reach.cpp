#include "empty_reach.hpp"

#include <algorithm>

namespace gridshadow {
namespace {

// Chessboard distance transform of one level in place: d holds 0 at occupied cells and
// kMaxEmptyReach elsewhere. A forward raster pass takes each cell's 13 neighbours that come
// before it, a backward pass the 13 after it; with unit weights over the whole 26-neighbourhood
// this is exact for the chessboard metric.
void chessboard_transform(uint8_t* d, glm::ivec3 res) {
    const auto at = [&](int x, int y, int z) -> uint8_t& {
        return d[static_cast<std::size_t>(x) +
                 static_cast<std::size_t>(res.x) * (static_cast<std::size_t>(y) + static_cast<std::size_t>(res.y) * z)];
    };
    auto relax = [&](int x, int y, int z, int sign) {
        uint8_t& v = at(x, y, z);
        if (v == 0) return;
        int best = v;
        // The 13 neighbours on the side `sign` has already visited: dz = -sign layer (9),
        // same layer dy = -sign row (3), same row dx = -sign (1).
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const int nx = x + dx, ny = y + dy, nz = z - sign;
                if (nz < 0 || nz >= res.z || ny < 0 || ny >= res.y || nx < 0 || nx >= res.x) continue;
                best = std::min(best, at(nx, ny, nz) + 1);
            }
        for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y - sign;
            if (ny < 0 || ny >= res.y || nx < 0 || nx >= res.x) continue;
            best = std::min(best, at(nx, ny, z) + 1);
        }
        if (const int nx = x - sign; nx >= 0 && nx < res.x) best = std::min(best, at(nx, y, z) + 1);
        v = static_cast<uint8_t>(std::min<int>(best, kMaxEmptyReach));
    };
    for (int z = 0; z < res.z; ++z)
        for (int y = 0; y < res.y; ++y)
            for (int x = 0; x < res.x; ++x) relax(x, y, z, 1);
    for (int z = res.z - 1; z >= 0; --z)
        for (int y = res.y - 1; y >= 0; --y)
            for (int x = res.x - 1; x >= 0; --x) relax(x, y, z, -1);
}

}  // namespace

std::vector<uint8_t> compute_empty_reach(const TwoLevelGrid& g) {
    std::vector<uint8_t> d(g.cells.size());
    for (std::size_t i = 0; i < g.cells.size(); ++i) d[i] = g.cells[i].count == 0 ? kMaxEmptyReach : 0;
    if (g.coarse_cell_count() <= g.cells.size()) chessboard_transform(d.data(), g.coarse.resolution);
    for (const SubgridRecord& s : g.subgrids)
        chessboard_transform(d.data() + s.cells_begin, unpack_subgrid_resolution(s.resolution_packed));
    return d;
}

std::vector<uint8_t> empty_reach_where_it_pays(const TwoLevelGrid& g) {
    std::vector<uint8_t> d = compute_empty_reach(g);
    double radius = 0.0;
    std::size_t empty = 0;
    for (std::size_t i = 0; i < d.size(); ++i)
        if (d[i] > 0) {
            radius += d[i] - 1;
            ++empty;
        }
    if (empty == 0 || radius < kMinMeanJump * static_cast<double>(empty)) d.clear();
    return d;
}

}  // namespace gridshadow
