// The CPU mirror of the shader traversal: the grid walk finds exactly what testing every caster
// finds (so it never skips a cell that matters), and the cells it visits cover the segment.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>

#include "cpu_traverse.hpp"
#include "empty_reach.hpp"
#include "grid_builder.hpp"
#include "grid_reference.hpp"
#include "loop_cap.hpp"
#include "scene.hpp"
#include "triangle_plane.hpp"

namespace gridshadow {
namespace {

const std::string kTeapot = std::string(GRIDSHADOW_SOURCE_DIR) + "/meshes/teapot.obj";

// Every caster tested, with the walk's arithmetic (`division`: its model of the divider).
bool brute_force(const GridScene& gs, const ShadowRay& r, const DivisionError& division = {}) {
    for (std::size_t i = 0; i < gs.scene.triangles.size(); ++i)
        if (gs.scene.caster[i] && static_cast<int>(i) != r.exclude &&
            intersect_watertight(gs.scene.triangles[i], r.origin, r.dir, 0.0f, r.t_max, division))
            return true;
    return false;
}

GridScene teapot_grid(const BuildOptions& opt) {
    static const LoadedScene scene = load_scene_input(kTeapot, {});
    BuildReport report;
    return {scene.geometry, build_grid(scene.geometry, opt, report)};
}

// The teapot far from the origin and scaled, where an ulp is a large distance.
GridScene far_teapot_grid(const BuildOptions& opt) {
    static const SceneGeometry scene = [] {
        SceneGeometry s = load_scene_input(kTeapot, {}).geometry;
        for (Triangle& t : s.triangles)
            for (glm::vec3& v : t) v = glm::vec3(glm::dvec3(3e5, 1e5, -2e5) + 100.0 * glm::dvec3(v));
        return s;
    }();
    BuildReport report;
    return {scene, build_grid(scene, opt, report)};
}

GridScene stadium_grid(const BuildOptions& opt) {
    BuildReport report;
    GridScene gs{test::teapot_stadium(), build_grid(test::teapot_stadium(), opt, report)};
    EXPECT_GT(gs.grid.subgrids.size(), 0u);
    return gs;
}

// The coarse pieces are contiguous in t and each lies in its cell's box enlarged by the coarse
// margin; in a coarse cell with a sub-grid the fine pieces are contiguous, each in its fine cell
// enlarged by delta, and what they leave of the coarse piece is outside the sub-grid's box
// (sampled points are not inside the box shrunk by delta). A piece the walk jumped from lies in
// the cube of cells it jumped over instead, and every cell of that cube must be empty. Checked
// in double (convex boxes).
void expect_covering(const GridScene& gs, const ShadowRay& r, const std::vector<VisitedCell>& v,
                     std::size_t i) {
    const TwoLevelGrid& g = gs.grid;
    auto point = [&](double t) {
        glm::dvec3 p;
        for (int a = 0; a < 3; ++a) p[a] = static_cast<double>(r.origin[a]) + t * r.dir[a];
        return p;
    };
    auto expect_in_cell = [&](const VisitedCell& c, std::size_t k) {
        const GridLevel level = c.subgrid < 0 ? g.coarse : subgrid_level(g.subgrids[static_cast<std::size_t>(c.subgrid)]);
        const double margin = c.subgrid < 0 ? coarse_margin(g.delta) : g.delta;
        const glm::ivec3 first = glm::max(c.ijk - c.jump, glm::ivec3(0));
        const glm::ivec3 last = glm::min(c.ijk + c.jump, level.resolution - 1);
        const std::size_t base = c.subgrid < 0 ? 0 : g.subgrids[static_cast<std::size_t>(c.subgrid)].cells_begin;
        for (int z = first.z; c.jump > 0 && z <= last.z; ++z)
            for (int y = first.y; y <= last.y; ++y)
                for (int x = first.x; x <= last.x; ++x)
                    ASSERT_EQ(g.cells[base + cell_linear_index(level.resolution, {x, y, z})].count, 0u)
                        << "segment " << i << " piece " << k << " jumped over a cell that is not empty";
        const glm::vec3 lo = cell_min_corner(level, first), hi = cell_min_corner(level, last + 1);
        for (float t : {c.t_enter, std::max(c.t_enter, c.t_exit)}) {
            const glm::dvec3 p = point(t);
            for (int a = 0; a < 3; ++a) {
                // A fine walk starts and ends on its box's faces moved out by delta, computed in
                // float: a piece may reach that far, give or take a few ulps of the terms of
                // o + t * d (t's rounding is relative to t, not to the position).
                const double slack = c.subgrid < 0 ? 0.0
                                                   : std::ldexp(std::abs(r.origin[a]) + std::abs(t * r.dir[a]), -20);
                ASSERT_GE(p[a], lo[a] - margin - slack) << "segment " << i << " piece " << k << " axis " << a;
                ASSERT_LE(p[a], hi[a] + margin + slack) << "segment " << i << " piece " << k << " axis " << a;
            }
        }
    };
    auto expect_outside_box = [&](const GridLevel& fine, double t0, double t1, std::size_t k) {
        const glm::vec3 lo = fine.origin, hi = cell_min_corner(fine, fine.resolution);
        for (double f : {0.25, 0.5, 0.75}) {
            const glm::dvec3 p = point(t0 + f * (t1 - t0));
            bool deep_inside = true;
            for (int a = 0; a < 3; ++a) deep_inside = deep_inside && p[a] > lo[a] + g.delta && p[a] < hi[a] - g.delta;
            ASSERT_FALSE(deep_inside) << "segment " << i << ": the walk skips part of sub-grid box before piece " << k
                                      << " t " << t0 << ".." << t1 << " p " << p.x << "," << p.y << "," << p.z
                                      << " box " << lo.x << "," << lo.y << "," << lo.z << " .. " << hi.x << "," << hi.y << "," << hi.z;
        }
    };
    std::size_t last_coarse = v.size();
    for (std::size_t k = 0; k < v.size();) {
        const VisitedCell& c = v[k];
        ASSERT_EQ(c.subgrid, -1) << "segment " << i << " piece " << k << ": fine piece outside a split cell";
        expect_in_cell(c, k);
        if (last_coarse < v.size()) {
            ASSERT_EQ(c.t_enter, v[last_coarse].t_exit) << "gap before coarse piece " << k << " of segment " << i;
        }
        last_coarse = k++;
        if (!c.split) continue;
        const int s = static_cast<int>(g.cells[cell_linear_index(g.coarse.resolution, c.ijk)].begin);
        const GridLevel fine = subgrid_level(g.subgrids[static_cast<std::size_t>(s)]);
        double covered = c.t_enter;
        for (bool first = true; k < v.size() && v[k].subgrid >= 0; ++k, first = false) {
            ASSERT_EQ(v[k].subgrid, s);
            expect_in_cell(v[k], k);
            if (first) {
                if (v[k].t_enter > c.t_enter) expect_outside_box(fine, c.t_enter, v[k].t_enter, k);
            } else {
                // Overlap is harmless, a gap is not: far from the origin the point where a fine
                // walk starts can round into a cell the segment has already left, whose exit t
                // lies before the entry t; the walk then steps on from that exit.
                ASSERT_LE(v[k].t_enter, covered) << "gap before fine piece " << k << " of segment " << i;
            }
            covered = std::max(v[k].t_enter, v[k].t_exit);
        }
        if (covered < c.t_exit) expect_outside_box(fine, covered, c.t_exit, k);
    }
}

struct Case {
    const char* name;
    BuildOptions opt;
    int scene = 0;  ///< 0 the teapot, 1 on a caster ground 20 diagonals wide (shared lists), 2 far away
    bool jumps = false;  ///< jumps through empty space forced on, where the rule leaves them off
};

std::vector<Case> cases() {
    BuildOptions two8, two32, uni, single;
    two8.budget = 8;
    two32.budget = 32;
    uni.uniform_resolution = 20;
    single.uniform_resolution = 1;
    BuildOptions dense8 = two8;  // mostly empty coarse cells: coarse jumps too
    dense8.coarse_density = 1.0;
    return {{"twolevel-8", two8},        {"twolevel-32", two32},          {"uniform-20", uni},
            {"one-cell", single},        {"stadium-32", two32, 1},        {"far-8", two8, 2},
            {"jumps-8", two8, 0, true},  {"jumps-dense-8", dense8, 0, true}, {"jumps-uniform-20", uni, 0, true},
            {"jumps-stadium-32", two32, 1, true}, {"jumps-far-8", two8, 2, true}};
}

GridScene case_grid(const Case& c) {
    GridScene gs = c.scene == 1 ? stadium_grid(c.opt) : c.scene == 2 ? far_teapot_grid(c.opt) : teapot_grid(c.opt);
    if (c.jumps) gs.grid.empty_reach = compute_empty_reach(gs.grid);
    return gs;
}

TEST(CpuTraverse, GridWalkFindsExactlyWhatBruteForceFinds) {
    for (const Case& c : cases()) {
        SCOPED_TRACE(c.name);
        const GridScene gs = case_grid(c);
        const auto rays = test::stress_segments(gs, 4000, 5);
        int hits = 0, jumps = 0;
        for (std::size_t i = 0; i < rays.size(); ++i) {
            const bool expect = brute_force(gs, rays[i]);
            hits += expect;
            std::vector<VisitedCell> visited;
            ASSERT_EQ(trace_shadow_ray_cpu(gs, rays[i], {}, nullptr, &visited), expect) << "segment " << i;
            // One cell lists every caster: nothing to cover.
            if (!expect && gs.grid.cells.size() > 1) expect_covering(gs, rays[i], visited, i);
            for (const VisitedCell& v : visited) jumps += v.jump > 0;
        }
        EXPECT_GT(hits, 200);
        EXPECT_LT(hits, 3800);
        if (c.jumps) {
            EXPECT_GT(jumps, 1000) << "the walk hardly jumps";
        }
    }
}

// The model itself: every quotient moved by the stated ulps (up, down), or by a fixed amount in
// [-ulps, ulps] that the operands and the site decide (scattered: the same inputs, the same
// result, as a deterministic divider gives), correctly rounded with 0 ulps.
TEST(DivisionError, MovesQuotientsByTheStatedUlps) {
    const float a = 1.0f, b = 3.0f, q = a / b;
    EXPECT_EQ(DivisionError{}.divide(a, b, 0), q);
    EXPECT_EQ(DivisionError({3, DivisionError::Mode::up}).divide(a, b, 0),
              std::nextafter(std::nextafter(std::nextafter(q, 1.0f), 1.0f), 1.0f));
    EXPECT_EQ(DivisionError({1, DivisionError::Mode::down}).divide(a, b, 0), std::nextafter(q, 0.0f));
    const DivisionError s{3, DivisionError::Mode::scattered};
    int moved = 0;
    for (uint32_t site = 0; site < 200; ++site) {
        const float r = s.divide(a, b, site);
        EXPECT_EQ(r, s.divide(a, b, site));
        const int ulps = std::abs(static_cast<int>(std::bit_cast<uint32_t>(r)) - static_cast<int>(std::bit_cast<uint32_t>(q)));
        EXPECT_LE(ulps, 3);
        moved += ulps > 0;
    }
    EXPECT_GT(moved, 100);
}

// Exact on any driver (docs/design.md §2 C6): with every division and reciprocal of the walk and
// the watertight test off by up to 3 ulps — all up, all down, or scattered per operation — the
// grid walk still finds exactly what testing every caster (with the same arithmetic) finds, and
// its cells cover each segment, on every test grid: delta covers the error. The same grids built
// without margins are caught at 1 ulp.
int walk_mismatches(const GridScene& gs, const std::vector<ShadowRay>& rays, const TraceSwitches& sw, bool covering) {
    int wrong = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const ShadowRay& r = rays[i];
        const bool expect = brute_force(gs, r, sw.division);
        std::vector<VisitedCell> visited;
        const bool got = trace_shadow_ray_cpu(gs, r, sw, nullptr, &visited);
        wrong += got != expect;
        if (covering && !expect && got == expect && gs.grid.cells.size() > 1) expect_covering(gs, r, visited, i);
    }
    return wrong;
}

TEST(DivisionError, WalkCoversUnderThreeUlpsOfDivisionError) {
    for (const Case& c : cases()) {
        SCOPED_TRACE(c.name);
        const GridScene gs = case_grid(c);
        const auto rays = test::stress_segments(gs, 1000, 17);
        for (DivisionError::Mode mode : {DivisionError::Mode::up, DivisionError::Mode::down, DivisionError::Mode::scattered}) {
            TraceSwitches sw;
            sw.division = {3, mode};
            EXPECT_EQ(walk_mismatches(gs, rays, sw, true), 0) << "mode " << static_cast<int>(mode);
        }
    }
}

TEST(DivisionError, GridsWithoutMarginsAreCaughtAtOneUlp) {
    int caught = 0, exact_arithmetic = 0;
    for (Case c : cases()) {
        c.opt.margin_scale = 0.0f;
        const GridScene gs = case_grid(c);
        const auto rays = test::stress_segments(gs, 1000, 17);
        exact_arithmetic += walk_mismatches(gs, rays, {}, false);
        for (DivisionError::Mode mode : {DivisionError::Mode::up, DivisionError::Mode::down, DivisionError::Mode::scattered}) {
            TraceSwitches sw;
            sw.division = {1, mode};
            caught += walk_mismatches(gs, rays, sw, false);
        }
    }
    std::cout << "[ broken   ] no margins: " << caught << " wrong answers at 1 ulp of division error, "
              << exact_arithmetic << " with correctly rounded division\n";
    EXPECT_GT(caught, 0);
}

// The bound that decides where walks may reach a driver's loop cap (loop_cap.hpp) holds: no
// stress segment's walk visits more cells and tests more triangles than it allows, on every
// test grid; on one cell it is exact (the list, and the loop's one entry).
TEST(LoopCap, BoundCoversEveryWalk) {
    for (const Case& c : cases()) {
        SCOPED_TRACE(c.name);
        const GridScene gs = case_grid(c);
        const WalkLoopBound b = walk_loop_bound(gs.grid);
        EXPECT_GE(b.per_group, b.per_pixel);
        EXPECT_LE(b.per_group, kShaderGroupPixels * b.per_pixel);
        uint64_t worst = 0;
        for (const ShadowRay& r : test::stress_segments(gs, 4000, 13)) {
            TraceCounters k;
            (void)trace_shadow_ray_cpu(gs, r, {}, &k);
            worst = std::max<uint64_t>(worst, static_cast<uint64_t>(k.coarse_steps + k.fine_steps + k.triangle_tests));
        }
        std::cout << "[ bound    ] " << c.name << ": worst walk " << worst << " cells + tests, bound " << b.per_pixel
                  << " per pixel, " << b.per_group << " per group of " << kShaderGroupPixels << "\n";
        EXPECT_LE(worst, b.per_pixel);
        if (gs.grid.cells.size() == 1) {
            EXPECT_EQ(b.per_pixel, uint64_t{gs.grid.cells[0].count} + 1u);
        }
    }
    // Passes: none below the cap; above it enough for the group's whole work at cap / 5 a pass.
    const WalkLoopBound small{100, 800}, large{100000, 800000};
    EXPECT_EQ(resume_passes_needed(small, kGallivmLoopCap), 0);
    EXPECT_EQ(resume_passes_needed(small, 0), 0);
    EXPECT_EQ(resume_passes_needed(large, kGallivmLoopCap), 800000 / (kGallivmLoopCap / 5) + 2);
    EXPECT_EQ(resume_passes_needed(small, 10, true), 100 / 2 + 1);
}

// Two hand-built grids where one segment takes every iteration the bound counts but the loop
// entries: a column of leaf cells, and one cell whose sub-grid is a column, with a segment
// along the column past triangles it never hits. A bound that forgot a cell's list or the
// fine lists falls below the walk; one that counted much more than the entries would not be
// tight. (The stress walks above come nowhere near the bound on the builder's grids.)
TEST(LoopCap, BoundIsTightOnAColumn) {
    constexpr int kCells = 20, kPerCell = 7, kShared = 3;
    // Small triangles in the corner of the column's cross-section: listed, never on the segment.
    auto corner_triangle = [](float z) {
        return Triangle{glm::vec3(0.8f, 0.8f, z), glm::vec3(0.9f, 0.8f, z), glm::vec3(0.8f, 0.9f, z)};
    };
    const ShadowRay along{glm::vec3(0.5f, 0.5f, 0.001f), glm::vec3(0.0f, 0.0f, 0.998f), 1.0f, -1};
    auto walk = [&](const GridScene& gs) {
        TraceCounters k;
        EXPECT_FALSE(trace_shadow_ray_cpu(gs, along, {}, &k));
        return static_cast<uint64_t>(k.coarse_steps + k.fine_steps + k.triangle_tests);
    };
    {
        GridScene gs;
        gs.grid.coarse.origin = glm::vec3(0.0f);
        gs.grid.coarse.cell_size = glm::vec3(1.0f, 1.0f, 1.0f / kCells);
        gs.grid.coarse.resolution = glm::ivec3(1, 1, kCells);
        for (int c = 0; c < kCells; ++c) {
            gs.grid.cells.push_back({static_cast<uint32_t>(gs.grid.references.size()), kPerCell});
            for (int t = 0; t < kPerCell; ++t) {
                gs.grid.references.push_back(static_cast<uint32_t>(gs.scene.triangles.size()));
                gs.scene.triangles.push_back(corner_triangle((c + 0.5f) / kCells));
                gs.scene.caster.push_back(1);
            }
        }
        const uint64_t w = walk(gs);
        EXPECT_EQ(w, uint64_t{kCells} * (1 + kPerCell));
        const WalkLoopBound b = walk_loop_bound(gs.grid);
        EXPECT_GE(b.per_pixel, w);
        EXPECT_LE(b.per_pixel, w + 4u * kCells + 1u) << "more than the four inner loops' entries per cell";
    }
    {
        GridScene gs;
        gs.grid.coarse.origin = glm::vec3(0.0f);
        gs.grid.coarse.cell_size = glm::vec3(1.0f);
        gs.grid.coarse.resolution = glm::ivec3(1);
        gs.grid.cells.push_back({0, kSubgridFlag});
        SubgridRecord sg{};
        sg.origin = glm::vec3(0.0f);
        sg.cell_size = glm::vec3(1.0f, 1.0f, 1.0f / kCells);
        sg.resolution_packed = pack_subgrid_resolution(glm::ivec3(1, 1, kCells));
        sg.cells_begin = 1;
        sg.shared_begin = 0;
        sg.shared_count = kShared;
        gs.grid.subgrids.push_back(sg);
        auto add = [&](float z) {
            gs.grid.references.push_back(static_cast<uint32_t>(gs.scene.triangles.size()));
            gs.scene.triangles.push_back(corner_triangle(z));
            gs.scene.caster.push_back(1);
        };
        for (int t = 0; t < kShared; ++t) add(0.5f);
        for (int c = 0; c < kCells; ++c) {
            gs.grid.cells.push_back({static_cast<uint32_t>(gs.grid.references.size()), kPerCell});
            for (int t = 0; t < kPerCell; ++t) add((c + 0.5f) / kCells);
        }
        const uint64_t w = walk(gs);
        EXPECT_EQ(w, 1u + kShared + uint64_t{kCells} * (1 + kPerCell));
        const WalkLoopBound b = walk_loop_bound(gs.grid);
        EXPECT_GE(b.per_pixel, w);
        // Per fine step the entries of the cell loop's triangle and fine-step loops and a step the
        // bound allows beyond the column's (its fine_steps is rx + ry + rz + 3).
        EXPECT_LE(b.per_pixel, w + 4u * (kCells + 5u) + 10u) << "more than the loop entries per fine step";
    }
}

TEST(CpuTraverse, SkipSwitchesDoNotChangeAnswers) {
    BuildOptions opt;
    opt.budget = 16;
    const GridScene gs = teapot_grid(opt);
    const auto rays = test::stress_segments(gs, 1500, 9);
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const bool ref = trace_shadow_ray_cpu(gs, rays[i]);
        for (int mask = 0; mask < 4; ++mask) {
            TraceSwitches sw;
            sw.clip_to_grid = mask & 1;
            sw.skip_empty = mask & 2;
            ASSERT_EQ(trace_shadow_ray_cpu(gs, rays[i], sw), ref) << "segment " << i << " mask " << mask;
        }
    }
}

// The coverage check bites: a fine walk that skips one cell of the segment leaves a gap.
TEST(CpuTraverse, CoverageCheckCatchesASkippedFineCell) {
    BuildOptions opt;
    opt.budget = 8;
    const GridScene gs = teapot_grid(opt);
    const auto rays = test::stress_segments(gs, 4000, 5);
    int caught = 0, tried = 0;
    for (std::size_t i = 0; i < rays.size() && tried < 20; ++i) {
        std::vector<VisitedCell> v;
        if (trace_shadow_ray_cpu(gs, rays[i], {}, nullptr, &v)) continue;
        // The second of three fine pieces in a row that each advance t: dropping it opens a gap.
        std::size_t k = 1;
        while (k + 1 < v.size() && !(v[k - 1].subgrid >= 0 && v[k].subgrid == v[k - 1].subgrid &&
                                     v[k + 1].subgrid == v[k].subgrid && v[k - 1].t_exit > v[k - 1].t_enter &&
                                     v[k].t_exit > v[k].t_enter))
            ++k;
        if (k + 1 >= v.size()) continue;
        v.erase(v.begin() + static_cast<std::ptrdiff_t>(k));
        ++tried;
        ::testing::TestPartResultArray failures;
        {
            ::testing::ScopedFakeTestPartResultReporter reporter(
                ::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD, &failures);
            expect_covering(gs, rays[i], v, i);
        }
        for (int f = 0; f < failures.size(); ++f)
            caught += std::string(failures.GetTestPartResult(f).message()).find("gap before fine piece") != std::string::npos;
    }
    EXPECT_EQ(tried, 20);
    EXPECT_EQ(caught, tried);
}

// Each empty cell's reach is the chessboard distance to the nearest cell that is not empty, in
// its own level, counted by brute force over every pair of cells.
TEST(EmptyReach, IsTheChessboardDistanceToTheNearestCellWithTriangles) {
    BuildOptions budget32, dense8;
    budget32.budget = 32;
    dense8.budget = 8;
    dense8.coarse_density = 1.0;
    for (const BuildOptions& opt : {budget32, dense8}) {
        const GridScene gs = teapot_grid(opt);
        const TwoLevelGrid& g = gs.grid;
        const std::vector<uint8_t> reach = compute_empty_reach(g);
        ASSERT_EQ(reach.size(), g.cells.size());
        std::vector<std::pair<std::size_t, GridLevel>> levels{{0, g.coarse}};
        for (const SubgridRecord& sg : g.subgrids) levels.emplace_back(sg.cells_begin, subgrid_level(sg));
        std::size_t wrong = 0, jumping = 0;
        for (const auto& [base, level] : levels) {
            const glm::ivec3 res = level.resolution;
            std::vector<glm::ivec3> full;
            for (int z = 0; z < res.z; ++z)
                for (int y = 0; y < res.y; ++y)
                    for (int x = 0; x < res.x; ++x)
                        if (g.cells[base + cell_linear_index(res, {x, y, z})].count != 0) full.push_back({x, y, z});
            for (int z = 0; z < res.z; ++z)
                for (int y = 0; y < res.y; ++y)
                    for (int x = 0; x < res.x; ++x) {
                        const std::size_t i = base + cell_linear_index(res, {x, y, z});
                        int want = 0;
                        if (g.cells[i].count == 0) {
                            want = kMaxEmptyReach;
                            for (const glm::ivec3& f : full)
                                want = std::min(want, std::max({std::abs(f.x - x), std::abs(f.y - y), std::abs(f.z - z)}));
                        }
                        wrong += reach[i] != want;
                        jumping += want >= 2;
                    }
        }
        EXPECT_EQ(wrong, 0u);
        EXPECT_GT(jumping, 500u);
    }
}

// The jumps are checked by the answers: a reach one cell too long lets the walk jump over
// cells with triangles, and both the brute-force answers and the coverage check see it.
TEST(CpuTraverse, OverlongJumpsAreCaught) {
    BuildOptions opt;
    opt.budget = 8;
    GridScene gs = teapot_grid(opt);
    gs.grid.empty_reach = compute_empty_reach(gs.grid);
    for (uint8_t& r : gs.grid.empty_reach)
        if (r > 0 && r < kMaxEmptyReach) ++r;
    const auto rays = test::stress_segments(gs, 4000, 5);
    int wrong = 0, caught = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        std::vector<VisitedCell> v;
        const bool got = trace_shadow_ray_cpu(gs, rays[i], {}, nullptr, &v);
        wrong += got != brute_force(gs, rays[i]);
        if (got) continue;
        ::testing::TestPartResultArray failures;
        {
            ::testing::ScopedFakeTestPartResultReporter reporter(
                ::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD, &failures);
            expect_covering(gs, rays[i], v, i);
        }
        for (int f = 0; f < failures.size(); ++f)
            caught += std::string(failures.GetTestPartResult(f).message()).find("jumped over a cell that is not empty") !=
                      std::string::npos;
    }
    std::cout << "[ broken   ] reach one cell too long: " << wrong << " of " << rays.size()
              << " answers wrong, " << caught << " jumps over cells with triangles caught\n";
    EXPECT_GT(wrong, 10);
    EXPECT_GT(caught, 100);
}

// The walk is what makes it correct: a walk that stops one cell early must be caught.
TEST(CpuTraverse, DisablingTheFineLevelIsCaught) {
    BuildOptions opt;
    opt.budget = 8;
    const GridScene gs = teapot_grid(opt);
    const auto rays = test::stress_segments(gs, 2000, 3);
    int wrong = 0;
    TraceSwitches no_fine;
    no_fine.use_fine = false;
    for (const ShadowRay& r : rays) wrong += trace_shadow_ray_cpu(gs, r, no_fine) != brute_force(gs, r);
    EXPECT_GT(wrong, 20);
}

TEST(Watertight, RaysThroughSharedEdgesAndVerticesAlwaysHit) {
    // A fan and a strip of triangles; rays aimed exactly at shared vertices and edge points.
    std::mt19937 rng(2);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<Triangle> tris;
    const int n = 12;
    std::vector<glm::vec3> ring;
    for (int i = 0; i < n; ++i) ring.push_back(glm::vec3(std::cos(0.5236f * i), std::sin(0.5236f * i), 0.1f * u(rng)));
    const glm::vec3 hub(0.01f, -0.02f, 0.03f);
    for (int i = 0; i < n; ++i) tris.push_back({hub, ring[i], ring[(i + 1) % n]});
    int misses = 0, rays = 0;
    for (int k = 0; k < 20000; ++k) {
        const int i = static_cast<int>(rng() % n);
        const float s = 0.5f * (u(rng) + 1.0f);
        const glm::vec3 target = k % 3 == 0 ? hub : hub + s * (ring[i] - hub);  // on a shared edge
        const glm::vec3 o(3.0f * u(rng), 3.0f * u(rng), 2.0f + u(rng));
        bool hit = false;
        for (const Triangle& t : tris) hit = hit || intersect_watertight(t, o, 2.0f * (target - o), 0.0f, 1.0f);
        ++rays;
        misses += !hit;
    }
    EXPECT_EQ(misses, 0) << "of " << rays;
}

// Regression (found by fuzz_gsg under UBSan): a walk starting far outside the grid (no clipping)
// converted a huge float cell coordinate to int, undefined behaviour. It is clamped as a float
// now, in the shader too; every visited cell is in range.
TEST(CpuTraverse, WalkStartingFarOutsideTheGridStaysInRange) {
    BuildOptions opt;
    opt.budget = 8;
    const GridScene gs = teapot_grid(opt);
    TraceSwitches sw;
    sw.clip_to_grid = false;
    for (float far : {1e12f, -1e30f, 3e38f}) {
        ShadowRay ray;
        ray.origin = glm::vec3(far, 0.25f * far, 0.5f);
        ray.dir = -ray.origin;
        std::vector<VisitedCell> visited;
        (void)trace_shadow_ray_cpu(gs, ray, sw, nullptr, &visited);
        for (const VisitedCell& v : visited)
            for (int a = 0; a < 3; ++a) {
                EXPECT_GE(v.ijk[a], 0) << far;
                const int res = v.subgrid < 0
                                    ? gs.grid.coarse.resolution[a]
                                    : unpack_subgrid_resolution(
                                          gs.grid.subgrids[static_cast<std::size_t>(v.subgrid)]
                                              .resolution_packed)[a];
                EXPECT_LT(v.ijk[a], res) << far;
            }
    }
}

}  // namespace
}  // namespace gridshadow
