// The refinement probe decides a sub-grid step from its fullest cells alone; its verdict must be
// the one every cell's exact list gives, on levels where the shortcut could go wrong.
#include <gtest/gtest.h>

#include "grid_builder.hpp"
#include "refinement_step.hpp"
#include "scene.hpp"

namespace gridshadow {
namespace {

struct Step {
    GridLevel level;
    uint32_t budget;
};

struct Teapot {
    SceneGeometry geometry;
    std::vector<uint32_t> casters;
    float delta = 0.0f;
    std::vector<Step> steps;  ///< its box tiled at 4..128 cells per axis, budgets 8..48
};

const Teapot& teapot() {
    static const Teapot t = [] {
        Teapot r;
        r.geometry = load_scene_input(std::string(GRIDSHADOW_SOURCE_DIR) + "/meshes/teapot.obj", {}).geometry;
        glm::vec3 lo(INFINITY), hi(-INFINITY);
        for (std::size_t i = 0; i < r.geometry.triangles.size(); ++i) {
            if (!r.geometry.caster[i]) continue;
            r.casters.push_back(static_cast<uint32_t>(i));
            for (const glm::vec3& v : r.geometry.triangles[i]) {
                lo = glm::min(lo, v);
                hi = glm::max(hi, v);
            }
        }
        r.delta = grid_margin(lo, hi);
        for (uint32_t budget : {8u, 16u, 32u, 48u})
            for (int res : {4, 8, 12, 16, 24, 32, 48, 64, 96, 128}) {
                Step s{{}, budget};
                s.level.origin = lo - 2.0f * r.delta;
                s.level.resolution = glm::ivec3(res);
                s.level.cell_size = (hi + 2.0f * r.delta - s.level.origin) / static_cast<float>(res);
                r.steps.push_back(s);
            }
        return r;
    }();
    return t;
}

using Probe = StepVerdict (*)(const GridLevel&, float, std::span<const Triangle>, std::span<const uint32_t>,
                              const CandidateRanges&, uint32_t, const AssignOptions&);

// Deliberately broken: decides from the fullest candidate cell alone.
StepVerdict fullest_cell_only(const GridLevel& level, float delta, std::span<const Triangle> tris,
                              std::span<const uint32_t> ids, const CandidateRanges& ranges, uint32_t budget,
                              const AssignOptions& opt) {
    const std::vector<uint32_t> candidates = candidates_per_cell(level, ranges);
    const auto c = static_cast<std::size_t>(std::max_element(candidates.begin(), candidates.end()) - candidates.begin());
    if (candidates[c] <= budget) return {};
    const glm::ivec3 res = level.resolution;
    const glm::ivec3 ijk(static_cast<int>(c % res.x), static_cast<int>((c / res.x) % res.y),
                         static_cast<int>(c / (static_cast<std::size_t>(res.x) * res.y)));
    AssignCounters counters;
    const std::vector<uint32_t> list = cell_list(level, delta, tris, ids, ijk, opt, counters);
    if (list.size() <= budget) return {};
    return {true, !share_one_point(tris, list)};
}

// Steps where `probe` and the reference disagree; `kinds` counts the reference's verdicts
// (nothing over, over but all through one point, over and refinable).
std::size_t disagreements(Probe probe, int kinds[3]) {
    const Teapot& t = teapot();
    std::size_t wrong = 0;
    for (const Step& s : t.steps) {
        const CandidateRanges ranges = candidate_ranges(s.level, t.delta, t.geometry.triangles, t.casters, true);
        const StepVerdict want = assess_step(s.level, t.delta, t.geometry.triangles, t.casters, ranges, s.budget, {});
        const StepVerdict got = probe(s.level, t.delta, t.geometry.triangles, t.casters, ranges, s.budget, {});
        ++kinds[!want.over ? 0 : want.refine ? 2 : 1];
        wrong += !(got == want);
    }
    return wrong;
}

TEST(RefinementStep, ProbeGivesTheVerdictOfEveryCellsExactList) {
    int kinds[3] = {0, 0, 0};
    EXPECT_EQ(disagreements(probe_step, kinds), 0u);
    // Every verdict occurs, so each of the probe's ways out is compared.
    EXPECT_GT(kinds[0], 0) << "no step within budget";
    EXPECT_GT(kinds[1], 0) << "no step over budget only where triangles meet at one point";
    EXPECT_GT(kinds[2], 0) << "no refinable step";
}

// The comparison bites: a probe that looks at the fullest cell alone is caught.
TEST(RefinementStep, AProbeOfTheFullestCellAloneIsCaught) {
    int kinds[3] = {0, 0, 0};
    EXPECT_GT(disagreements(fullest_cell_only, kinds), 0u);
}

}  // namespace
}  // namespace gridshadow
