#include "list_clusters.hpp"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>

namespace gridshadow {
namespace {

struct Item {
    glm::vec3 centroid;
    uint32_t id;
};

// Splits items[begin, end) at a multiple of kClusterSize along the centroids' widest axis until
// each part is a cluster; writes each cluster's size at its first position.
void split(std::vector<Item>& items, std::size_t begin, std::size_t end, std::vector<uint8_t>& size) {
    const std::size_t n = end - begin;
    if (n <= kClusterSize) {
        size[begin] = n > 1 ? static_cast<uint8_t>(n) : 0;  // a single triangle needs no box
        return;
    }
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (std::size_t i = begin; i < end; ++i) {
        lo = glm::min(lo, items[i].centroid);
        hi = glm::max(hi, items[i].centroid);
    }
    const glm::vec3 e = hi - lo;
    const int axis = e.x >= e.y ? (e.x >= e.z ? 0 : 2) : (e.y >= e.z ? 1 : 2);
    std::sort(items.begin() + static_cast<std::ptrdiff_t>(begin), items.begin() + static_cast<std::ptrdiff_t>(end),
              [axis](const Item& a, const Item& b) {
                  return a.centroid[axis] != b.centroid[axis] ? a.centroid[axis] < b.centroid[axis] : a.id < b.id;
              });
    // Half the clusters on each side (full clusters first).
    const std::size_t clusters = (n + kClusterSize - 1) / kClusterSize;
    const std::size_t mid = begin + (clusters + 1) / 2 * kClusterSize;
    split(items, begin, mid, size);
    split(items, mid, end, size);
}

// The float box holding [lo - margin, hi + margin] (computed in double, rounded outward).
Bounds enlarged(glm::vec3 lo, glm::vec3 hi, float margin) {
    Bounds b;
    for (int a = 0; a < 3; ++a) {
        b.lo[a] = std::nextafter(static_cast<float>(static_cast<double>(lo[a]) - margin), -INFINITY);
        b.hi[a] = std::nextafter(static_cast<float>(static_cast<double>(hi[a]) + margin), INFINITY);
    }
    return b;
}

// Clusters the list refs[begin, begin + count) of a cell whose enlarged box is `cell`.
void cluster_list(TwoLevelGrid& g, uint32_t begin, uint32_t count, const SceneGeometry& scene, const Bounds& cell) {
    if (count <= kClusterSize) return;
    std::vector<uint32_t>& refs = g.references;
    std::vector<Item> items(count);
    for (uint32_t i = 0; i < count; ++i) {
        const uint32_t id = refs[begin + i];
        const Triangle& t = scene.triangles[id];
        items[i] = {(t[0] + t[1] + t[2]) / 3.0f, id};
    }
    // Sorted by id first: the splits see the same sequence whatever order the list came in.
    std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.id < b.id; });
    std::vector<uint8_t> size(count, 0);
    split(items, 0, count, size);
    for (uint32_t i = 0; i < count; ++i) {
        refs[begin + i] = items[i].id;
        g.cluster[begin + i] = size[i];
    }
    for (uint32_t i = 0; i < count; ++i) {
        if (size[i] == 0) continue;
        ListCluster c{begin + i, size[i], {glm::vec3(INFINITY), glm::vec3(-INFINITY)}};
        for (uint32_t k = i; k < i + size[i]; ++k)
            for (const glm::vec3& v : scene.triangles[items[k].id]) c.box = {glm::min(c.box.lo, v), glm::max(c.box.hi, v)};
        c.box = {glm::max(c.box.lo, cell.lo), glm::min(c.box.hi, cell.hi)};
        g.clusters.push_back(c);
    }
}

}  // namespace

void cluster_lists(TwoLevelGrid& g, const SceneGeometry& scene) {
    g.cluster.clear();
    g.clusters.clear();
    if (g.cells.size() == 1 && g.subgrids.empty()) return;
    g.cluster.assign(g.references.size(), 0);
    const float coarse = coarse_margin(g.delta);
    const glm::ivec3 res = g.coarse.resolution;
    for (int z = 0; z < res.z; ++z)
        for (int y = 0; y < res.y; ++y)
            for (int x = 0; x < res.x; ++x) {
                const glm::ivec3 ijk(x, y, z);
                const CellRecord& c = g.cells[cell_linear_index(res, ijk)];
                if (c.count == 0) continue;
                const Bounds box = enlarged(cell_min_corner(g.coarse, ijk), cell_min_corner(g.coarse, ijk + 1), coarse);
                if ((c.count & kSubgridFlag) == 0) {
                    cluster_list(g, c.begin, c.count, scene, box);
                    continue;
                }
                const SubgridRecord& s = g.subgrids[c.begin];
                cluster_list(g, s.shared_begin, s.shared_count, scene, box);
                const GridLevel fine = subgrid_level(s);
                for (int k = 0; k < fine.resolution.z; ++k)
                    for (int j = 0; j < fine.resolution.y; ++j)
                        for (int i = 0; i < fine.resolution.x; ++i) {
                            const glm::ivec3 f(i, j, k);
                            const CellRecord& fc = g.cells[s.cells_begin + cell_linear_index(fine.resolution, f)];
                            if (fc.count != 0)
                                cluster_list(g, fc.begin, fc.count, scene,
                                             enlarged(cell_min_corner(fine, f), cell_min_corner(fine, f + 1), g.delta));
                        }
            }
    std::sort(g.clusters.begin(), g.clusters.end(), [](const ListCluster& a, const ListCluster& b) { return a.first < b.first; });
}

const ListCluster* cluster_at(const TwoLevelGrid& g, uint32_t r) {
    if (r >= g.cluster.size() || g.cluster[r] == 0) return nullptr;
    const auto it = std::lower_bound(g.clusters.begin(), g.clusters.end(), r,
                                     [](const ListCluster& c, uint32_t first) { return c.first < first; });
    return it != g.clusters.end() && it->first == r ? &*it : nullptr;
}

}  // namespace gridshadow
