#pragma once
// Clusters in the grid's lists (docs/design.md §3, "Clusters in the lists"): every list longer than
// a cluster is reordered into groups of at most kClusterSize neighbouring triangles, and the walk
// tests a group's box against the segment before its triangles, skipping the group where the box
// is missed. What a BVH's leaves and last levels buy, inside a grid cell.

#include <cstdint>

#include "grid.hpp"

namespace gridshadow {

/// Most references a cluster holds.
inline constexpr uint32_t kClusterSize = 4;

/// Reorders every leaf cell's and shared list's references of `g` into clusters (recursive
/// median splits of the triangles' centroids along their widest axis, ties by id: the order
/// depends on the list's set alone, so clustering again changes nothing) and sets g.cluster: the
/// size of the cluster that starts at each reference, 0 inside one and in lists of at most
/// kClusterSize (whose triangles are tested without a box). A grid of one cell (Method::brute)
/// is left as it is.
void cluster_lists(TwoLevelGrid& g, const SceneGeometry& scene);

/// The box of the `n` triangles listed from reference `r`: their vertices' float bounds.
[[nodiscard]] Bounds cluster_box(const TwoLevelGrid& g, const SceneGeometry& scene, uint32_t r, uint32_t n);

}  // namespace gridshadow
