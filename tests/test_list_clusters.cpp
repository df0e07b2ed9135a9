// The lists' clusters (list_clusters.hpp): each list is a permutation of itself, cut into clusters
// of 2 to kClusterSize triangles (singletons and short lists without a box), the same whatever
// order a list longer than a cluster came in.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "grid_builder.hpp"
#include "list_clusters.hpp"
#include "scene.hpp"

namespace gridshadow {
namespace {

TEST(ListClusters, ListsArePermutedIntoClustersIndependentlyOfTheirOrder) {
    const LoadedScene scene = load_scene_input(std::string(GRIDSHADOW_SOURCE_DIR) + "/meshes/teapot.obj", {});
    BuildReport report;
    BuildOptions opt;
    opt.budget = 32;
    const TwoLevelGrid built = build_grid(scene.geometry, opt, report);
    ASSERT_EQ(built.cluster.size(), built.references.size());
    // Shuffle every list, cluster again: the same grid.
    TwoLevelGrid shuffled = built;
    std::mt19937 rng(3);
    std::size_t clustered_lists = 0, clusters = 0;
    auto each_list = [&](auto&& f) {
        for (const CellRecord& c : built.cells)
            if (c.count != 0 && (c.count & kSubgridFlag) == 0) f(c.begin, c.count);
        for (const SubgridRecord& s : built.subgrids) f(s.shared_begin, s.shared_count);
    };
    each_list([&](uint32_t b, uint32_t n) {
        // Short lists are not clustered and keep their order.
        if (n > kClusterSize) std::shuffle(shuffled.references.begin() + b, shuffled.references.begin() + b + n, rng);
        std::vector<uint32_t> ids(built.references.begin() + b, built.references.begin() + b + n);
        std::sort(ids.begin(), ids.end());
        EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end()) << "a triangle twice in a list";
        // Clusters tile the list (with singletons between them), none longer than kClusterSize.
        uint32_t covered = 0;
        for (uint32_t r = b; r < b + n; ++r) {
            const uint32_t k = built.cluster[r];
            if (n <= kClusterSize) EXPECT_EQ(k, 0u);
            if (k == 0) continue;
            EXPECT_GE(k, 2u);
            EXPECT_LE(k, kClusterSize);
            EXPECT_LE(r + k, b + n);
            for (uint32_t j = r + 1; j < r + k; ++j) EXPECT_EQ(built.cluster[j], 0u) << "clusters overlap";
            covered += k;
            ++clusters;
            r += k - 1;
        }
        EXPECT_GE(covered + (n > kClusterSize ? (n + kClusterSize - 1) / kClusterSize : n), n);
        clustered_lists += n > kClusterSize;
    });
    cluster_lists(shuffled, scene.geometry);
    EXPECT_EQ(shuffled.references, built.references);
    EXPECT_EQ(shuffled.cluster, built.cluster);
    EXPECT_GT(clustered_lists, 10u);
    EXPECT_GT(clusters, clustered_lists);
    // A grid of one cell (brute force) keeps its plain list.
    TwoLevelGrid one = single_cell_grid(scene.geometry);
    cluster_lists(one, scene.geometry);
    EXPECT_TRUE(one.cluster.empty());
}

}  // namespace
}  // namespace gridshadow
