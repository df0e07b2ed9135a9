// The bench's lockstep model (tools/bench/simd_model.hpp): each ray's replayed loop passes are its
// CPU-mirror walk in the shader's loops, lanes in lockstep run each loop as long as the costliest
// lane and at least once, and a group's passes lie between its costliest lane alone and all its
// lanes one after another, equal to one lane where the lanes are the same.
#include <gtest/gtest.h>

#include "cpu_traverse.hpp"
#include "bvh_build.hpp"
#include "bvh_traverse.hpp"
#include "grid_builder.hpp"
#include "grid_reference.hpp"
#include "segment_box.hpp"
#include "scene.hpp"
#include "simd_model.hpp"

namespace gridshadow {
namespace {

using bench::LoopPasses;

GridScene teapot_grid() {
    static const LoadedScene scene = load_scene_input(std::string(GRIDSHADOW_SOURCE_DIR) + "/meshes/teapot.obj", {});
    BuildReport report;
    return {scene.geometry, build_grid(scene.geometry, BuildOptions{}, report)};
}

// The ground spans every coarse cell, so every sub-grid has a shared list.
GridScene stadium_grid() {
    BuildReport report;
    return {test::teapot_stadium(), build_grid(test::teapot_stadium(), BuildOptions{}, report)};
}

std::vector<ShadowRay> rays_of(const GridScene& gs, uint32_t seed) { return test::stress_segments(gs, 3000, seed); }

void expect_le(const LoopPasses& a, const LoopPasses& b, const char* what) {
    EXPECT_LE(a.coarse, b.coarse) << what;
    EXPECT_LE(a.skip, b.skip) << what;
    EXPECT_LE(a.lists, b.lists) << what;
    EXPECT_LE(a.tests, b.tests) << what;
    EXPECT_LE(a.fine, b.fine) << what;
}

// What a ray's walk holds beyond the mirror's counters, read from the cells it visited: the
// lists the triangle loop ran to their end (each costs the pass that finds r == end), the
// excluded triangle's iterations (the shader's loop runs them, the counter does not), the fine
// walks that ended by themselves (each costs the pass whose step finds the end), the non-empty
// coarse cells, whether the walk ended among empty coarse cells, and the clusters passed whole
// (list_clusters.hpp: one iteration each, their triangles untested).
struct WalkFacts {
    int lists_run_out = 0, excluded = 0, fine_walks_ended = 0, nonempty_coarse = 0, clusters_passed = 0;
    bool ends_in_empty_coarse = false;
};

WalkFacts facts(const GridScene& gs, const ShadowRay& r) {
    std::vector<VisitedCell> v;
    const bool blocked = trace_shadow_ray_cpu(gs, r, {}, nullptr, &v);
    const TwoLevelGrid& g = gs.grid;
    WalkFacts f;
    bool hit = false;
    // One list the triangle loop runs over, in the walk's order; false once a reference hits.
    auto run = [&](const CellRecord& list) {
        for (uint32_t k = list.begin; k < list.begin + list.count; ++k) {
            if (const uint32_t n = cluster_passed(gs, k, r, box_inverse(r.dir)); n > 0) {
                ++f.clusters_passed;
                k += n - 1;
                continue;
            }
            const auto id = static_cast<int>(g.references[k]);
            if (id == r.exclude) {
                ++f.excluded;
                continue;
            }
            if (blocked && intersect_watertight(gs.scene.triangles[static_cast<std::size_t>(id)], r.origin, r.dir, 0.0f, r.t_max)) {
                hit = true;
                return;
            }
        }
        f.lists_run_out += list.count > 0;
    };
    for (std::size_t i = 0; i < v.size() && !hit; ++i) {
        if (v[i].subgrid >= 0) continue;
        const CellRecord& c = g.cells[cell_linear_index(g.coarse.resolution, v[i].ijk)];
        f.nonempty_coarse += c.count != 0;
        if (!v[i].split) {
            run(c);
            continue;
        }
        const SubgridRecord& sg = g.subgrids[c.begin];
        run({sg.shared_begin, sg.shared_count});
        bool walked = false;
        for (std::size_t j = i + 1; j < v.size() && v[j].subgrid >= 0 && !hit; ++j) {
            walked = true;
            run(g.cells[sg.cells_begin + cell_linear_index(subgrid_level(sg).resolution, v[j].ijk)]);
        }
        f.fine_walks_ended += walked && !hit;
    }
    f.ends_in_empty_coarse = !v.empty() && v.back().subgrid < 0 && !v.back().split &&
                             g.cells[cell_linear_index(g.coarse.resolution, v.back().ijk)].count == 0;
    return f;
}

TEST(SimdModel, EachRaysPassesAreTheMirrorsWalkInTheShadersLoops) {
    for (int scene = 0; scene < 2; ++scene) {
        const GridScene gs = scene == 0 ? teapot_grid() : stadium_grid();
        ASSERT_GT(gs.grid.subgrids.size(), 0u);
        for (const bool skip_empty_coarse : {false, true}) {
            SCOPED_TRACE(testing::Message() << (scene == 0 ? "teapot" : "stadium") << ", empty-coarse loop " << skip_empty_coarse);
            WalkFacts all;
            for (const ShadowRay& r : rays_of(gs, 7)) {
                TraceCounters k;
                (void)trace_shadow_ray_cpu(gs, r, {}, &k);
                const WalkFacts f = facts(gs, r);
                const LoopPasses p = bench::lane_passes(gs, r, skip_empty_coarse, nullptr);
                ASSERT_EQ(p.tests, k.triangle_tests + f.excluded + f.lists_run_out + f.clusters_passed);
                ASSERT_EQ(p.fine, k.fine_steps + f.fine_walks_ended);
                if (skip_empty_coarse) {
                    // A pass per empty coarse cell and one more per coarse step, where the loop
                    // finds its cell not empty.
                    ASSERT_EQ(p.skip, k.coarse_steps);
                    ASSERT_EQ(p.coarse, f.nonempty_coarse + (f.ends_in_empty_coarse ? 1 : 0));
                } else {
                    ASSERT_EQ(p.skip, 0);
                    ASSERT_EQ(p.coarse, k.coarse_steps);
                }
                all.lists_run_out += f.lists_run_out;
                all.clusters_passed += f.clusters_passed;
                all.excluded += f.excluded;
                all.fine_walks_ended += f.fine_walks_ended;
                all.ends_in_empty_coarse = all.ends_in_empty_coarse || f.ends_in_empty_coarse;
            }
            // The rays reach every part of the replay.
            EXPECT_GT(all.lists_run_out, 0);
            EXPECT_GT(all.excluded, 0);
            EXPECT_GT(all.fine_walks_ended, 0);
            EXPECT_GT(all.clusters_passed, 0);
            if (scene == 0) {
                EXPECT_TRUE(all.ends_in_empty_coarse);
            }
        }
    }
}

// Two hand-written lanes. A: one coarse step, lists (3 tests, 2 fine passes), (1, 1). B: a coarse
// step with one list (2, 1), then a walk that ends after two empty coarse cells.
TEST(SimdModel, LockstepRunsEachLoopAsLongAsItsCostliestLaneAndAtLeastOnce) {
    using bench::detail::Lane;
    const Lane a{{0, {{3, 2}, {1, 1}}}};
    const Lane b{{0, {{2, 1}}}, {2, {}}};
    LoopPasses p = bench::detail::lockstep_passes({&a, &b}, true, true);
    // Coarse pass 0: 1 empty-coarse pass (the minimum), 2 list passes: tests max(3, 2) then 1,
    // fine max(2, 1) then 1. Coarse pass 1 (B alone): 2 empty-coarse passes, then the list loop, the
    // triangle loop and the fine walk once each with no lane in them.
    EXPECT_EQ(p.coarse, 2);
    EXPECT_EQ(p.skip, 1 + 2);
    EXPECT_EQ(p.lists, 2 + 1);
    EXPECT_EQ(p.tests, 3 + 1 + 1);
    EXPECT_EQ(p.fine, 2 + 1 + 1);
    // Without the empty-coarse loop and without sub-grids: no such loops at all.
    p = bench::detail::lockstep_passes({&a, &b}, false, false);
    EXPECT_EQ(p.skip, 0);
    EXPECT_EQ(p.lists, 0);
    EXPECT_EQ(p.fine, 0);
    EXPECT_EQ(p.tests, 3 + 1 + 1);
}

TEST(SimdModel, AGroupOfOneRayRepeatedRunsWhatTheRayRunsAlone) {
    const GridScene gs = teapot_grid();
    std::vector<ShadowRay> rays;
    for (const ShadowRay& r : rays_of(gs, 11))
        for (int k = 0; k < 8; ++k) rays.push_back(r);
    const bench::SimdModel eight = bench::model_simd_groups(gs, rays, 8, true, nullptr);
    ASSERT_GT(eight.groups, 0u);
    const LoopPasses& a = eight.lockstep;
    const LoopPasses& b = eight.costliest_alone;
    EXPECT_DOUBLE_EQ(a.coarse, b.coarse);
    EXPECT_DOUBLE_EQ(a.skip, b.skip);
    EXPECT_DOUBLE_EQ(a.lists, b.lists);
    EXPECT_DOUBLE_EQ(a.tests, b.tests);
    EXPECT_DOUBLE_EQ(a.fine, b.fine);
}

TEST(SimdModel, LockstepLiesBetweenTheCostliestLaneAndEveryLaneInTurn) {
    for (int scene = 0; scene < 2; ++scene) {
        const GridScene gs = scene == 0 ? teapot_grid() : stadium_grid();
        const std::vector<ShadowRay> rays = rays_of(gs, 5);
        const bench::SimdModel eight = bench::model_simd_groups(gs, rays, 8, true, nullptr);
        const bench::SimdModel one = bench::model_simd_groups(gs, rays, 1, true, nullptr);
        ASSERT_GT(eight.groups, 0u);
        // Per group: at least the costliest lane alone; at most its lanes one after another (the
        // groups of one, summed; the means are per group, so scale both to totals).
        expect_le(eight.costliest_alone, eight.lockstep, "costliest lane <= lockstep");
        auto total = [](LoopPasses p, double n) {
            for (double* v : {&p.coarse, &p.skip, &p.lists, &p.tests, &p.fine}) *v *= n;
            return p;
        };
        expect_le(total(eight.lockstep, static_cast<double>(eight.groups)), total(one.lockstep, static_cast<double>(one.groups)),
                  "lockstep <= lanes in turn");
        // These incoherent segments wait for each other: strictly more than the costliest lane.
        EXPECT_GT(eight.lockstep.tests, eight.costliest_alone.tests);
        EXPECT_GT(eight.lockstep.fine, eight.costliest_alone.fine);
        // The same visits per walking ray whatever the grouping.
        EXPECT_DOUBLE_EQ(eight.coarse_cells_per_ray, one.coarse_cells_per_ray);
        EXPECT_DOUBLE_EQ(eight.fine_cells_per_ray, one.fine_cells_per_ray);
    }
}

// The BVH peer's lanes: one node-loop pass per node visit, and leaf-test passes that are the
// mirror's tests plus the excluded triangle's iterations plus one where the loop ran out; in
// lockstep a group of one ray runs what it runs alone, and a group at least its costliest lane.
TEST(SimdModel, BvhLanesAreTheMirrorsWalkAndLockstepBoundsThem) {
    GridScene gs = stadium_grid();
    gs.bvh = build_bvh(gs.scene);
    const auto rays = rays_of(gs, 9);
    for (const ShadowRay& r : rays) {
        BvhCounters k;
        std::vector<BvhVisit> visits;
        (void)trace_shadow_ray_bvh_cpu(gs, r, &k, &visits);
        const std::vector<int> lane = bench::bvh_lane(gs, r);
        ASSERT_EQ(static_cast<int>(lane.size()), k.nodes);
        int passes = 0, ran_out = 0, excluded = 0;
        for (std::size_t v = 0; v < lane.size(); ++v) {
            passes += lane[v];
            ran_out += !visits[v].hit;
        }
        excluded = passes - ran_out - k.triangle_tests;  // the excluded triangle's iterations
        ASSERT_GE(excluded, 0);
        const bench::BvhSimdModel one = bench::model_bvh_simd_groups(gs, {r}, 8);
        const bench::BvhSimdModel repeated = bench::model_bvh_simd_groups(gs, std::vector<ShadowRay>(8, r), 8);
        EXPECT_EQ(one.lockstep.nodes, repeated.lockstep.nodes);
        EXPECT_EQ(one.lockstep.tests, repeated.lockstep.tests);
    }
    const bench::BvhSimdModel m = bench::model_bvh_simd_groups(gs, rays, 8);
    ASSERT_GT(m.groups, 0u);
    EXPECT_GE(m.lockstep.nodes, m.costliest_alone.nodes);
    EXPECT_GE(m.lockstep.tests, m.costliest_alone.tests);
    EXPECT_GT(m.lockstep.tests, m.costliest_alone.tests) << "lanes in different leaves wait for each other";
}

}  // namespace
}  // namespace gridshadow
