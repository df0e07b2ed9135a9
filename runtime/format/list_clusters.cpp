#include "list_clusters.hpp"

#include <algorithm>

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

void cluster_list(std::vector<uint32_t>& refs, uint32_t begin, uint32_t count, const SceneGeometry& scene,
                  std::vector<uint8_t>& cluster) {
    if (count <= kClusterSize) return;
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
        cluster[begin + i] = size[i];
    }
}

}  // namespace

void cluster_lists(TwoLevelGrid& g, const SceneGeometry& scene) {
    g.cluster.clear();
    if (g.cells.size() == 1 && g.subgrids.empty()) return;
    g.cluster.assign(g.references.size(), 0);
    for (const CellRecord& c : g.cells)
        if (c.count != 0 && (c.count & kSubgridFlag) == 0) cluster_list(g.references, c.begin, c.count, scene, g.cluster);
    for (const SubgridRecord& s : g.subgrids) cluster_list(g.references, s.shared_begin, s.shared_count, scene, g.cluster);
}

Bounds cluster_box(const TwoLevelGrid& g, const SceneGeometry& scene, uint32_t r, uint32_t n) {
    Bounds b{glm::vec3(INFINITY), glm::vec3(-INFINITY)};
    for (uint32_t i = r; i < r + n; ++i)
        for (const glm::vec3& v : scene.triangles[g.references[i]]) b = {glm::min(b.lo, v), glm::max(b.hi, v)};
    return b;
}

}  // namespace gridshadow
