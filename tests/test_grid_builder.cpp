// docs/design.md §3: budgets met where geometrically possible, what cannot be met reported, work
// skipped where the scene does not need it, builds deterministic.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "grid_builder.hpp"
#include "grid_file.hpp"
#include "grid_reference.hpp"
#include "grid_stats.hpp"
#include "memory_limit.hpp"
#include "scene.hpp"

namespace gridshadow {
namespace {

const std::string kTeapot = std::string(GRIDSHADOW_SOURCE_DIR) + "/meshes/teapot.obj";

const LoadedScene& teapot() {
    static const LoadedScene scene = load_scene_input(kTeapot, {});
    return scene;
}

bool box_contains(const OverBudgetCell& o, glm::vec3 p) {
    return glm::all(glm::lessThanEqual(o.box_min, p)) && glm::all(glm::lessThanEqual(p, o.box_max));
}

// 100 triangles through one point: no subdivision separates them.
std::vector<Triangle> fan_through(glm::vec3 hub) {
    std::vector<Triangle> fan;
    for (int i = 0; i < 100; ++i) {
        const float a = 0.0628f * static_cast<float>(i), b = a + 0.05f;
        fan.push_back({hub, hub + glm::vec3(std::cos(a), std::sin(a), 0.3f),
                       hub + glm::vec3(std::cos(b), std::sin(b), -0.2f)});
    }
    return fan;
}

class TeapotBudget : public ::testing::TestWithParam<uint32_t> {};

TEST_P(TeapotBudget, EveryVoxelWithinBudgetExceptAtTheResolutionCap) {
    BuildOptions opt;
    opt.budget = GetParam();
    BuildReport report;
    const TwoLevelGrid grid = build_grid(teapot().geometry, opt, report);
    const GridStats st = compute_grid_stats(grid, opt.budget);
    EXPECT_EQ(st.voxels_over_budget, report.over_budget_voxels);
    EXPECT_GT(st.subgrids, 0u);
    for (std::size_t c = 0; c < grid.coarse_cell_count(); ++c) {
        const CellRecord& cell = grid.cells[c];
        if (!(cell.count & kSubgridFlag)) {
            EXPECT_LE(cell.count, opt.budget) << "coarse leaf " << c;
            continue;
        }
        const SubgridRecord& sg = grid.subgrids[cell.begin];
        const glm::ivec3 res = unpack_subgrid_resolution(sg.resolution_packed);
        const std::size_t n = static_cast<std::size_t>(res.x) * res.y * res.z;
        for (std::size_t f = 0; f < n; ++f) {
            const CellRecord& fine = grid.cells[sg.cells_begin + f];
            if (fine.count <= opt.budget) continue;
            // Over budget only where subdivision cannot help: the cap was reached, or every
            // triangle of the voxel passes through one point.
            const std::span<const uint32_t> ids(grid.references.data() + fine.begin, fine.count);
            bool one_point = false;
            for (const glm::vec3& p : teapot().geometry.triangles[ids[0]]) {
                bool all = true;
                for (uint32_t id : ids) {
                    const Triangle& t = teapot().geometry.triangles[id];
                    all = all && (t[0] == p || t[1] == p || t[2] == p);
                }
                one_point = one_point || all;
            }
            const SubgridStop stop = report.subgrid_stops.at(cell.begin);
            EXPECT_NE(stop, SubgridStop::budget_met) << "sub-grid " << cell.begin;
            if (stop == SubgridStop::point_singular) {
                EXPECT_TRUE(one_point);
            }
            if (stop == SubgridStop::resolution_cap) {
                EXPECT_EQ(res, glm::ivec3(opt.max_fine_resolution));
            }
            if (stop == SubgridStop::memory_cap) {
                EXPECT_GT(static_cast<double>(n) * opt.refine_factor * opt.refine_factor *
                              opt.refine_factor,
                          opt.max_fine_cells_per_triangle * opt.budget)
                    << "a memory-capped sub-grid must be large";
            }
        }
    }
    // The teapot's worst places are the lid apex and the bottom centre, where the tessellation
    // puts 40 triangles through one point (at budget 8 the spout's folded lip joins them).
    const glm::vec3 apex(0.0f, 0.0f, 3.15f), bottom(0.0f, 0.0f, 0.0f);
    if (opt.budget < 40) {
        ASSERT_FALSE(report.worst.empty());
    }
    for (const OverBudgetCell& o : report.worst) {
        if (opt.budget == 8 && o.triangles < 40) continue;
        EXPECT_TRUE(box_contains(o, apex) || box_contains(o, bottom))
            << o.triangles << " triangles in a voxel near " << o.shared_vertex.x << ","
            << o.shared_vertex.y << "," << o.shared_vertex.z;
        EXPECT_NE(o.reason.find("all 40 triangles meet at one point"), std::string::npos) << o.reason;
    }
}

INSTANTIATE_TEST_SUITE_P(Budgets, TeapotBudget, ::testing::Values(8u, 16u, 32u, 64u));

TEST(GridBuilder, TeapotAtBudget64MeetsItEverywhere) {
    BuildOptions opt;
    opt.budget = 64;
    BuildReport report;
    const TwoLevelGrid grid = build_grid(teapot().geometry, opt, report);
    // 40 triangles at the apex fit a budget of 64: nothing is left over.
    EXPECT_EQ(compute_grid_stats(grid, 64).voxels_over_budget, 0u);
    EXPECT_EQ(report.subgrids_at_cap + report.subgrids_point_singular, 0u);
}

TEST(GridBuilder, SceneWithinBudgetIsOneCell) {
    const auto scene = test::caster_scene(
        {Triangle{glm::vec3(0), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)},
         Triangle{glm::vec3(0, 0, 1), glm::vec3(1, 0, 1), glm::vec3(0, 1, 2)}});
    BuildReport report;
    const TwoLevelGrid grid = build_grid(scene, BuildOptions{}, report);
    EXPECT_EQ(grid.coarse.resolution, glm::ivec3(1));
    EXPECT_TRUE(grid.subgrids.empty());
    ASSERT_EQ(grid.cells.size(), 1u);
    EXPECT_EQ(grid.cells[0].count, 2u);
}

// A scene within the budget but over kOneCellMaxCasters is still walked: its one coarse cell
// gets a sub-grid (testing all its casters per ray costs more than the walk), with every
// fine cell within the budget; at kOneCellMaxCasters it stays one cell.
TEST(GridBuilder, SceneWithinBudgetButNotTinyGetsASubgrid) {
    std::vector<Triangle> tris;
    for (uint32_t i = 0; i <= kOneCellMaxCasters; ++i) {  // small triangles spread over a 3x3x3 box
        const glm::vec3 p(static_cast<float>(i % 3), static_cast<float>(i / 3 % 3), static_cast<float>(i / 9 % 3));
        tris.push_back(Triangle{p, p + glm::vec3(0.3f, 0, 0), p + glm::vec3(0, 0.3f, 0.2f)});
    }
    BuildOptions opt;
    opt.budget = 128;
    BuildReport report;
    const TwoLevelGrid walked = build_grid(test::caster_scene(tris), opt, report);
    EXPECT_EQ(walked.coarse.resolution, glm::ivec3(1));
    ASSERT_EQ(walked.subgrids.size(), 1u);
    const glm::ivec3 fr = unpack_subgrid_resolution(walked.subgrids[0].resolution_packed);
    EXPECT_GT(fr.x * fr.y * fr.z, 1);
    EXPECT_EQ(walked.subgrids[0].shared_count, 0u);
    EXPECT_EQ(compute_grid_stats(walked, opt.budget).voxels_over_budget, 0u);
    tris.pop_back();
    const TwoLevelGrid one = build_grid(test::caster_scene(tris), opt, report);
    EXPECT_TRUE(one.subgrids.empty());
    ASSERT_EQ(one.cells.size(), 1u);
    EXPECT_EQ(one.cells[0].count, kOneCellMaxCasters);
}

// The pre-pass's rule: only geometry outside the grid box (a receiver) lets a surface ray miss it.
TEST(GridBuilder, GeometryBeyondGridIsTheReceiversOutsideTheCastersBox) {
    GridScene gs;
    gs.scene = test::caster_scene(
        {Triangle{glm::vec3(0), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)},
         Triangle{glm::vec3(0, 0, 1), glm::vec3(1, 0, 1), glm::vec3(0, 1, 2)}});
    BuildReport report;
    gs.grid = build_grid(gs.scene, BuildOptions{}, report);
    EXPECT_FALSE(geometry_beyond_grid(gs));  // every vertex is a caster's, inside the padded box
    gs.scene.triangles.push_back(Triangle{glm::vec3(0.5f, 0.5f, 0.5f), glm::vec3(0.6f, 0.5f, 0.5f), glm::vec3(0.5f, 0.6f, 0.5f)});
    gs.scene.caster.push_back(0);
    EXPECT_FALSE(geometry_beyond_grid(gs));  // a receiver inside the box
    gs.scene.triangles.push_back(Triangle{glm::vec3(0.5f, 0.5f, 0.5f), glm::vec3(0.6f, 0.5f, 0.5f), glm::vec3(0.5f, 0.5f, 2.5f)});
    gs.scene.caster.push_back(0);
    EXPECT_TRUE(geometry_beyond_grid(gs));  // one vertex above the box
}

TEST(GridBuilder, NoSubgridsUnlessACellIsOverBudget) {
    std::mt19937 rng(3);
    const auto scene = test::caster_scene(test::random_triangles(rng, 300, glm::vec3(0), glm::vec3(10), 0.3f));
    BuildOptions opt;
    opt.budget = 1000;
    opt.coarse_resolution = glm::ivec3(4);
    BuildReport report;
    const TwoLevelGrid grid = build_grid(scene, opt, report);
    EXPECT_TRUE(grid.subgrids.empty());
    EXPECT_EQ(grid.cells.size(), 64u);
    opt.budget = 8;
    const TwoLevelGrid split = build_grid(scene, opt, report);
    EXPECT_FALSE(split.subgrids.empty());
}

TEST(GridBuilder, UniformGridHasNoSubgridsAndReportsOverBudget) {
    BuildOptions opt;
    opt.uniform_resolution = 10;
    BuildReport report;
    const TwoLevelGrid grid = build_grid(teapot().geometry, opt, report);
    EXPECT_EQ(grid.coarse.resolution, glm::ivec3(10));
    EXPECT_TRUE(grid.subgrids.empty());
    EXPECT_EQ(grid.cells.size(), 1000u);
    EXPECT_GT(report.over_budget_voxels, 0u);
    ASSERT_FALSE(report.worst.empty());
    EXPECT_NE(report.worst.front().reason.find("uniform"), std::string::npos);
}

TEST(GridBuilder, TrianglesThroughOnePointTerminateAndAreReported) {
    const glm::vec3 hub(0.25f, 0.5f, 0.75f);
    const std::vector<Triangle> fan = fan_through(hub);
    BuildOptions opt;
    opt.budget = 4;
    opt.max_fine_resolution = 16;
    BuildReport report;
    const TwoLevelGrid grid = build_grid(test::caster_scene(fan), opt, report);
    EXPECT_GT(report.subgrids_point_singular, 0u);
    ASSERT_FALSE(report.worst.empty());
    const OverBudgetCell& w = report.worst.front();
    EXPECT_EQ(w.shared_vertex, hub);
    EXPECT_EQ(w.shared_vertex_triangles, w.triangles);
    EXPECT_NE(w.reason.find("meet at one point"), std::string::npos);
    EXPECT_TRUE(validate_grid_scene({test::caster_scene(fan), grid}).empty());
}

TEST(GridBuilder, NoCastersGivesOneEmptyCell) {
    SceneGeometry scene = test::caster_scene({Triangle{glm::vec3(0), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)}});
    scene.caster[0] = 0;
    BuildReport report;
    const TwoLevelGrid grid = build_grid(scene, BuildOptions{}, report);
    ASSERT_EQ(grid.cells.size(), 1u);
    EXPECT_EQ(grid.cells[0].count, 0u);
    EXPECT_TRUE(grid.references.empty());
}

TEST(GridBuilder, DensityResolutionHandlesFlatBoxes) {
    const glm::ivec3 r = density_resolution(glm::vec3(10, 10, 1e-6f), 1000, 1.0, 256);
    EXPECT_EQ(r.z, 1);
    EXPECT_NEAR(r.x * r.y, 1000, 100);
    const glm::ivec3 cube = density_resolution(glm::vec3(2), 8000, 1.0, 256);
    EXPECT_EQ(cube, glm::ivec3(20));
}

TEST(GridBuilder, DensityResolutionOfZeroOrInfiniteExtentsIsOneCell) {
    // Regression (fuzz_ply/off/stl, UBSan): an infinite extent made r = inf * 0 = NaN, and NaN
    // was converted to int. Such an axis now gets one cell, as a flat one does.
    const glm::ivec3 r = density_resolution(glm::vec3(INFINITY, 1, 1), 1000, 1.0, 256);
    EXPECT_EQ(r, glm::ivec3(1));
    const glm::ivec3 zero = density_resolution(glm::vec3(0, 0, 0), 1000, 1e30, 256);
    EXPECT_EQ(zero, glm::ivec3(1));
}

// The build plans its memory before allocating: refused with both numbers and the option.
TEST(GridBuilder, MemoryLimitRefusesAHugeUniformGridBeforeAllocating) {
    BuildOptions opt;
    opt.uniform_resolution = 1024;  // 2^30 cells: tens of GiB
    opt.max_memory_bytes = 256 * kMiB;
    BuildReport report;
    try {
        (void)build_grid(teapot().geometry, opt, report);
        FAIL() << "a 1024^3 grid was built in 256 MiB";
    } catch (const MemoryLimitError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("1024x1024x1024 coarse cells"), std::string::npos) << what;
        EXPECT_NE(what.find("memory limit of 256 MiB"), std::string::npos) << what;
        EXPECT_NE(what.find("--max-memory"), std::string::npos) << what;
    }
}

TEST(GridBuilder, MemoryLimitRefusesSubgridsDeterministically) {
    BuildOptions opt;
    opt.budget = 8;
    opt.fine_density = 1e6;  // every sub-grid jumps to its resolution cap at once
    opt.max_fine_resolution = 1023;
    opt.max_fine_cells_per_triangle = 1e9;
    opt.max_memory_bytes = 64 * kMiB;
    for (int threads : {1, 2}) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        BuildReport report;
        EXPECT_THROW((void)build_grid(teapot().geometry, opt, report), MemoryLimitError) << threads;
    }
    // The default limit (half the machine's memory) builds the teapot as before.
    BuildOptions plain;
    BuildReport report;
    EXPECT_NO_THROW((void)build_grid(teapot().geometry, plain, report));
}

TEST(GridBuilder, DeterministicAcrossRunsAndThreadCounts) {
    BuildOptions opt;
    opt.budget = 8;
    BuildReport report;
    const GridScene a{teapot().geometry, build_grid(teapot().geometry, opt, report)};
    const GridScene b{teapot().geometry, build_grid(teapot().geometry, opt, report)};
    std::vector<std::byte> c_bytes;
    {
        tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
        c_bytes = serialize_grid_scene({teapot().geometry, build_grid(teapot().geometry, opt, report)});
    }
    EXPECT_EQ(serialize_grid_scene(a), serialize_grid_scene(b));
    EXPECT_EQ(serialize_grid_scene(a), c_bytes);
}

// A refinement step that gets refined away is decided from its fullest cells' exact lists alone.
// Assigning every step in full must give the same bytes and the same report, however the
// refinement stops; each case must take the probe's shortcut, or the comparison shows nothing.
TEST(GridBuilder, ProbedRefinementBuildsTheGridOfFullAssignment) {
    struct Case {
        const char* name;
        SceneGeometry scene;
        BuildOptions opt;
        SubgridStop stop;  ///< a way of stopping the case must show
        bool probes = true;  ///< whether some step must be refined past (the fan stops at once)
    };
    std::vector<Case> cases(4);
    cases[0] = {"teapot budget 8", teapot().geometry, {}, SubgridStop::point_singular};
    cases[0].opt.budget = 8;
    cases[1] = {"fan budget 4", test::caster_scene(fan_through(glm::vec3(0.25f, 0.5f, 0.75f))), {},
                SubgridStop::point_singular};
    cases[1].opt.budget = 4;
    cases[1].opt.max_fine_resolution = 16;
    cases[1].probes = false;
    cases[2] = {"teapot memory cap", teapot().geometry, {}, SubgridStop::memory_cap};
    cases[2].opt.budget = 4;
    cases[2].opt.max_fine_cells_per_triangle = 4.0;
    cases[3] = {"teapot resolution cap", teapot().geometry, {}, SubgridStop::resolution_cap};
    cases[3].opt.budget = 8;
    cases[3].opt.max_fine_resolution = 6;
    for (const Case& c : cases) {
        BuildReport probed, full;
        BuildOptions reference = c.opt;
        reference.probe_refinement = false;
        const TwoLevelGrid a = build_grid(c.scene, c.opt, probed);
        const TwoLevelGrid b = build_grid(c.scene, reference, full);
        EXPECT_EQ(serialize_grid_scene({c.scene, a}), serialize_grid_scene({c.scene, b})) << c.name;
        EXPECT_EQ(probed.subgrid_stops, full.subgrid_stops) << c.name;
        EXPECT_EQ(probed.refinement_steps, full.refinement_steps) << c.name;
        EXPECT_EQ(probed.fine_counters.candidates, full.fine_counters.candidates) << c.name;
        EXPECT_EQ(probed.fine_counters.exact_tests, full.fine_counters.exact_tests) << c.name;
        EXPECT_EQ(probed.fine_counters.exact_accepted, full.fine_counters.exact_accepted) << c.name;
        EXPECT_EQ(probed.over_budget_voxels, full.over_budget_voxels) << c.name;
        EXPECT_EQ(probed.probed_steps > 0, c.probes) << c.name;
        EXPECT_EQ(full.probed_steps, 0u) << c.name;
        EXPECT_NE(std::find(probed.subgrid_stops.begin(), probed.subgrid_stops.end(), c.stop),
                  probed.subgrid_stops.end())
            << c.name;
    }
}

TEST(GridBuilder, TeapotGridMatchesExactReference) {
    BuildOptions opt;
    opt.budget = 16;
    BuildReport report;
    const TwoLevelGrid grid = build_grid(teapot().geometry, opt, report);
    const auto d = test::compare_with_exact_reference(teapot().geometry, grid);
    EXPECT_EQ(d.missing, 0u) << d.first_problem;
    EXPECT_EQ(d.extra, 0u) << d.first_problem;
}

TEST(GridBuilder, SubgridsHugTheirTrianglesAndListSpanningOnesOnce) {
    const SceneGeometry& scene = test::teapot_stadium();
    const uint32_t ground0 = static_cast<uint32_t>(scene.triangles.size() - 2);
    ASSERT_TRUE(scene.caster[ground0] && scene.caster[ground0 + 1]);
    BuildOptions opt;
    opt.budget = 32;
    BuildReport report;
    const TwoLevelGrid grid = build_grid(scene, opt, report);
    ASSERT_GT(grid.subgrids.size(), 0u);
    const glm::vec3 cell = grid.coarse.cell_size;
    std::size_t with_ground = 0;
    double smallest = 1.0;
    for (std::size_t s = 0; s < grid.subgrids.size(); ++s) {
        const SubgridRecord& sg = grid.subgrids[s];
        for (uint32_t i = 0; i < sg.shared_count; ++i) {
            const uint32_t t = grid.references[sg.shared_begin + i];
            EXPECT_GE(t, ground0) << "sub-grid " << s << " shares teapot triangle " << t;
        }
        with_ground += sg.shared_count > 0;
        const GridLevel fine = subgrid_level(sg);
        const glm::vec3 box = cell_min_corner(fine, fine.resolution) - fine.origin;
        smallest = std::min(smallest, static_cast<double>(box.x) * box.y * box.z / (static_cast<double>(cell.x) * cell.y * cell.z));
        // The ground is in no fine cell of a sub-grid that shares it.
        if (sg.shared_count == 0) continue;
        const std::size_t n = static_cast<std::size_t>(fine.resolution.x) * fine.resolution.y * fine.resolution.z;
        for (std::size_t f = 0; f < n; ++f) {
            const CellRecord& c = grid.cells[sg.cells_begin + f];
            for (uint32_t r = c.begin; r < c.begin + c.count; ++r) ASSERT_LT(grid.references[r], ground0);
        }
    }
    EXPECT_EQ(with_ground, grid.subgrids.size()) << "the ground spans every coarse cell of the teapot";
    EXPECT_LT(smallest, 0.25) << "a sub-grid's box should hug the teapot, not fill its coarse cell";
    const auto d = test::compare_with_exact_reference(scene, grid);
    EXPECT_EQ(d.missing, 0u) << d.first_problem;
    EXPECT_EQ(d.extra, 0u) << d.first_problem;
}

// Far from the origin the margin is ulps of 10^5: the teapot at 0.3 of its size there is some 230
// ulps across. Sub-grid cells stay at least one margin wide on every axis they divide (smaller
// ones list what their neighbours list: the grid grew to hundreds of MB), the grid stays small
// and exact; with the cap off (0 margins) cells far below the margin appear.
std::pair<float, std::size_t> smallest_fine_cell_in_margins(double margins, std::size_t triangles) {
    SceneGeometry far;
    const SceneGeometry& base = teapot().geometry;
    for (std::size_t i = 0; i < std::min(triangles, base.triangles.size()); ++i) {
        Triangle t = base.triangles[i];
        for (glm::vec3& v : t) v = glm::vec3(1e5f, 0.0f, 0.0f) + 0.3f * v;
        far.triangles.push_back(t);
        far.caster.push_back(1);
    }
    BuildOptions opt;
    opt.budget = 8;
    opt.min_fine_cell_margins = margins;
    BuildReport report;
    const TwoLevelGrid grid = build_grid(far, opt, report);
    float smallest = INFINITY;
    for (const SubgridRecord& sg : grid.subgrids) {
        const GridLevel fine = subgrid_level(sg);
        for (int a = 0; a < 3; ++a)
            if (fine.resolution[a] > 1) smallest = std::min(smallest, fine.cell_size[a] / grid.delta);
    }
    return {smallest, grid.references.size()};
}

TEST(GridBuilder, FineCellsFarFromTheOriginStayAMarginWide) {
    const auto [smallest, references] = smallest_fine_cell_in_margins(1.0, 100000);
    EXPECT_GE(smallest, 1.0f);
    EXPECT_LT(references, 60u * teapot().geometry.triangles.size());
    const auto [uncapped, uncapped_references] = smallest_fine_cell_in_margins(0.0, 400);
    std::cout << "[ broken   ] no margin cap, 400 triangles: cells of " << uncapped << " margins, "
              << uncapped_references << " references\n";
    EXPECT_LT(uncapped, 0.5f) << "the test cannot tell cells below the margin";
}

// The reference check bites on both new parts: a sub-grid box that misses part of its triangles,
// and a spanning triangle dropped from a shared list.
TEST(GridBuilder, ShrunkSubgridBoxOrDroppedSharedTriangleIsCaught) {
    const SceneGeometry& scene = test::teapot_stadium();
    BuildOptions opt;
    opt.budget = 32;
    BuildReport report;
    const TwoLevelGrid good = build_grid(scene, opt, report);
    TwoLevelGrid shrunk = good;
    shrunk.subgrids[0].cell_size.x *= 0.9f;
    EXPECT_GT(test::compare_with_exact_reference(scene, shrunk).missing, 0u);
    TwoLevelGrid dropped = good;
    std::size_t s = 0;
    while (s < dropped.subgrids.size() && dropped.subgrids[s].shared_count == 0) ++s;
    ASSERT_LT(s, dropped.subgrids.size());
    --dropped.subgrids[s].shared_count;
    EXPECT_GT(test::compare_with_exact_reference(scene, dropped).missing, 0u);
}

}  // namespace
}  // namespace gridshadow
