// The bench's lockstep model (tools/bench/simd_model.hpp): each ray's replayed loop passes agree
// with what the CPU mirror counts for it, and a group's lockstep passes lie between its costliest
// lane alone and all its lanes one after another, equal to one lane where the lanes are the same.
#include <gtest/gtest.h>

#include "cpu_traverse.hpp"
#include "grid_builder.hpp"
#include "grid_reference.hpp"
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

std::vector<ShadowRay> rays_of(const GridScene& gs, uint32_t seed) {
    std::vector<ShadowRay> rays = test::stress_segments(gs, 3000, seed);
    // The mirror does not count the excluded triangle, the loop passes do: compare without one.
    for (ShadowRay& r : rays) r.exclude = -1;
    return rays;
}

void expect_le(const LoopPasses& a, const LoopPasses& b, const char* what) {
    EXPECT_LE(a.coarse, b.coarse) << what;
    EXPECT_LE(a.skip, b.skip) << what;
    EXPECT_LE(a.lists, b.lists) << what;
    EXPECT_LE(a.tests, b.tests) << what;
    EXPECT_LE(a.fine, b.fine) << what;
}

TEST(SimdModel, EachRaysPassesAreWhatTheMirrorCounts) {
    for (int scene = 0; scene < 2; ++scene) {
        const GridScene gs = scene == 0 ? teapot_grid() : stadium_grid();
        ASSERT_GT(gs.grid.subgrids.size(), 0u);
        for (const bool skip_empty_coarse : {false, true}) {
            SCOPED_TRACE(testing::Message() << (scene == 0 ? "teapot" : "stadium") << ", skip loop " << skip_empty_coarse);
            LoopPasses total;
            for (const ShadowRay& r : rays_of(gs, 7)) {
                TraceCounters k;
                (void)trace_shadow_ray_cpu(gs, r, {}, &k);
                const LoopPasses p = bench::lane_passes(gs, r, skip_empty_coarse, nullptr);
                ASSERT_EQ(p.tests, k.triangle_tests);
                ASSERT_EQ(p.coarse + p.skip, k.coarse_steps);
                if (!skip_empty_coarse) {
                    ASSERT_EQ(p.skip, 0);
                }
                // Each fine cell once, plus the pass that finds a fine walk ended (one per coarse step at most).
                ASSERT_GE(p.fine, k.fine_steps);
                ASSERT_LE(p.fine, k.fine_steps + p.coarse);
                total.skip += p.skip;
                total.tests += p.tests;
                total.fine += p.fine;
            }
            // The rays reach every part of the replay.
            EXPECT_GT(total.tests, 0);
            EXPECT_GT(total.fine, 0);
            if (skip_empty_coarse && scene == 0) {
                EXPECT_GT(total.skip, 0);
            }
        }
    }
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

}  // namespace
}  // namespace gridshadow
