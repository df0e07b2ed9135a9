// C1: the triangle-cell pairs of a built grid equal the brute-force exact CGAL test of all pairs.
#include <gtest/gtest.h>

#include <random>

#include "broken_overlap.hpp"
#include "grid_builder.hpp"
#include "grid_reference.hpp"

namespace gridshadow {
namespace {

using test::caster_scene;
using test::compare_with_exact_reference;

// Two tiny triangles at opposite corners pin the grid's bounds, so planes stay put when more
// triangles are added inside.
std::vector<Triangle> frame(glm::vec3 lo, glm::vec3 hi) {
    const glm::vec3 e = (hi - lo) * 1e-3f;
    return {Triangle{lo, lo + glm::vec3(e.x, 0, 0), lo + glm::vec3(0, e.y, e.z)},
            Triangle{hi, hi - glm::vec3(e.x, 0, 0), hi - glm::vec3(0, e.y, e.z)}};
}

std::vector<Triangle> adversarial_scene(glm::vec3 offset, float scale, const BuildOptions& opt,
                                        TwoLevelGrid* planes_from = nullptr) {
    std::mt19937 rng(7);
    const glm::vec3 lo = offset, hi = offset + glm::vec3(10.0f, 7.0f, 5.0f) * scale;
    auto tris = frame(lo, hi);
    auto more = test::random_triangles(rng, 300, lo, hi, 1.5f * scale);
    tris.insert(tris.end(), more.begin(), more.end());
    BuildReport report;
    const TwoLevelGrid first = build_grid(caster_scene(tris), opt, report);
    auto adv = test::adversarial_triangles(rng, first.coarse, 40, lo, hi);
    tris.insert(tris.end(), adv.begin(), adv.end());
    if (planes_from) *planes_from = first;
    return tris;
}

void expect_exact(const std::vector<Triangle>& tris, const BuildOptions& opt, bool want_subgrids) {
    const SceneGeometry scene = caster_scene(tris);
    BuildReport report;
    const TwoLevelGrid grid = build_grid(scene, opt, report);
    if (want_subgrids) {
        ASSERT_GT(grid.subgrids.size(), 0u) << "the fine level must be exercised";
    }
    const auto d = compare_with_exact_reference(scene, grid);
    EXPECT_GT(d.pairs_checked, 10000u);
    EXPECT_EQ(d.missing, 0u) << d.first_problem;
    EXPECT_EQ(d.extra, 0u) << d.first_problem;
    const AssignCounters& c = report.coarse_counters;
    EXPECT_EQ(c.candidates, c.accepted_inside + c.accepted_vertex + c.rejected_plane + c.exact_tests);
}

TEST(Exactness, RandomTrianglesTwoLevel) {
    std::mt19937 rng(1);
    auto tris = frame(glm::vec3(0), glm::vec3(8));
    auto more = test::random_triangles(rng, 800, glm::vec3(0), glm::vec3(8), 2.0f);
    tris.insert(tris.end(), more.begin(), more.end());
    BuildOptions opt;
    opt.budget = 8;
    expect_exact(tris, opt, true);
}

TEST(Exactness, AdversarialOnCellPlanesUniform) {
    BuildOptions opt;
    opt.uniform_resolution = 7;
    TwoLevelGrid before;
    const auto tris = adversarial_scene(glm::vec3(0), 1.0f, opt, &before);
    BuildReport report;
    const TwoLevelGrid after = build_grid(caster_scene(tris), opt, report);
    // The adversarial triangles were placed on `before`'s planes: the planes must not have moved.
    ASSERT_EQ(before.coarse.origin, after.coarse.origin);
    ASSERT_EQ(before.coarse.cell_size, after.coarse.cell_size);
    expect_exact(tris, opt, false);
}

TEST(Exactness, AdversarialTwoLevel) {
    BuildOptions opt;
    opt.budget = 4;
    opt.coarse_resolution = glm::ivec3(5, 4, 3);
    opt.max_fine_resolution = 12;
    expect_exact(adversarial_scene(glm::vec3(0), 1.0f, opt), opt, true);
}

TEST(Exactness, AdversarialFarFromOriginAndScaled) {
    for (auto [offset, scale] : {std::pair{glm::vec3(1e5f, -3e4f, 7e5f), 1000.0f},
                                 std::pair{glm::vec3(-20.0f, 50.0f, 100.0f), 1e-3f}}) {
        BuildOptions opt;
        opt.budget = 6;
        opt.coarse_resolution = glm::ivec3(6, 5, 4);
        opt.max_fine_resolution = 12;  // keeps the all-pairs reference quick
        SCOPED_TRACE(::testing::Message() << "offset " << offset.x << " scale " << scale);
        expect_exact(adversarial_scene(offset, scale, opt), opt, true);
    }
}

TEST(Exactness, PrefiltersChangeNothing) {
    BuildOptions on;
    on.budget = 4;
    on.coarse_resolution = glm::ivec3(5, 4, 3);
    on.max_fine_resolution = 12;
    const auto tris = adversarial_scene(glm::vec3(0), 1.0f, on);
    BuildOptions off = on;
    off.assign.prefilter_inside = false;
    off.assign.prefilter_vertex = false;
    off.assign.prefilter_plane = false;
    BuildReport r1, r2;
    const TwoLevelGrid a = build_grid(caster_scene(tris), on, r1);
    const TwoLevelGrid b = build_grid(caster_scene(tris), off, r2);
    EXPECT_EQ(a.references, b.references);
    ASSERT_EQ(a.cells.size(), b.cells.size());
    for (std::size_t i = 0; i < a.cells.size(); ++i) {
        EXPECT_EQ(a.cells[i].begin, b.cells[i].begin);
        EXPECT_EQ(a.cells[i].count, b.cells[i].count);
    }
    EXPECT_LT(r1.coarse_counters.exact_tests, r2.coarse_counters.exact_tests);
}

// The check bites: a float overlap test without the margin is caught.
TEST(Exactness, BrokenFloatOverlapWithoutMarginIsCaught) {
    BuildOptions opt;
    opt.uniform_resolution = 7;
    const auto tris = adversarial_scene(glm::vec3(0), 1.0f, opt);
    const SceneGeometry scene = caster_scene(tris);
    BuildReport report;
    const TwoLevelGrid good = build_grid(scene, opt, report);
    const TwoLevelGrid broken = test::rebuild_with_float_overlap(scene, good);
    const auto d = compare_with_exact_reference(scene, broken);
    EXPECT_GT(d.missing, 0u) << "triangles touching a cell within the margin must be found missing";
}

}  // namespace
}  // namespace gridshadow
