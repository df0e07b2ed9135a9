#pragma once
// Clusters in the grid's lists (docs/design.md §3, "Clusters in the lists"): every list longer than
// a cluster is reordered into groups of at most kClusterSize neighbouring triangles, and the walk
// tests a group's box against the segment before its triangles, skipping the group where the box
// is missed. What a BVH's leaves buy, inside a grid cell.

#include <cstdint>

#include "grid.hpp"

namespace gridshadow {

/// Most references a cluster holds.
inline constexpr uint32_t kClusterSize = 4;

/// Reorders every leaf cell's and shared list's references of `g` into clusters (recursive
/// median splits of the triangles' centroids along their widest axis, ties by id: the order
/// depends on the list's set alone, so clustering again changes nothing) and fills g.cluster and
/// g.clusters. A cluster's box is its triangles' float bounds clipped to the list's cell enlarged
/// by its margin (coarse cells and shared lists 2 delta, fine cells delta), rounded outward: the
/// walk finds a hit in a cell whose enlarged box holds the hit point (docs/design.md §2, C1 and
/// C2), so only that part of a triangle needs to be in its box. Lists of at most kClusterSize and
/// single triangles between clusters get none. A grid of one cell (Method::brute) is left as it is.
void cluster_lists(TwoLevelGrid& g, const SceneGeometry& scene);

/// The cluster that starts at reference `r`, or null.
[[nodiscard]] const ListCluster* cluster_at(const TwoLevelGrid& g, uint32_t r);

}  // namespace gridshadow
