#include "simd_model.hpp"

#include <algorithm>
#include <tuple>
#include <utility>

namespace gridshadow::bench {
namespace {

// One pass of the list loop for one lane: the triangle loop's iterations over that list, then
// the fine walk's passes to the next fine cell with triangles (or to the walk's end).
struct ListPass {
    int tests = 0;
    int fine = 0;
};

// One pass of the coarse loop for one lane: the empty coarse cells passed first, then its lists
// (none where the walk ended among the empty cells).
struct CoarsePass {
    int skip = 0;
    std::vector<ListPass> lists;
};

using Lane = std::vector<CoarsePass>;

// The triangle loop's iterations over a list (it stops after a hit) and whether it hit.
std::pair<int, bool> list_iterations(const GridScene& gs, const ShadowRay& ray, uint32_t begin, uint32_t count, bool blocked) {
    if (!blocked) return {static_cast<int>(count), false};
    for (uint32_t r = begin; r < begin + count; ++r) {
        const auto id = static_cast<int>(gs.grid.references[r]);
        if (id != ray.exclude &&
            intersect_watertight(gs.scene.triangles[static_cast<std::size_t>(id)], ray.origin, ray.dir, 0.0f, ray.t_max))
            return {static_cast<int>(r - begin + 1), true};
    }
    return {static_cast<int>(count), false};
}

// The lane program of one ray, from the cells the CPU mirror visited (traverse.glsl's order).
Lane replay(const GridScene& gs, const ShadowRay& ray, const std::vector<VisitedCell>& visited, bool blocked,
            bool skip_empty_coarse) {
    const TwoLevelGrid& g = gs.grid;
    Lane lane;
    int pending_skip = 0;
    for (std::size_t i = 0; i < visited.size();) {
        const VisitedCell& e = visited[i++];
        const CellRecord& c = g.cells[cell_linear_index(g.coarse.resolution, e.ijk)];
        if (!e.split) {
            if (c.count == 0 && skip_empty_coarse) {
                ++pending_skip;
                continue;
            }
            lane.push_back({pending_skip, {{list_iterations(gs, ray, c.begin, c.count, blocked).first, 0}}});
            pending_skip = 0;
            continue;
        }
        const SubgridRecord& sg = g.subgrids[c.begin];
        const GridLevel fine = subgrid_level(sg);
        CoarsePass p{pending_skip, {}};
        pending_skip = 0;
        auto [tests, hit] = list_iterations(gs, ray, sg.shared_begin, sg.shared_count, blocked);
        int passes = 0;
        bool walked = false;
        for (; !hit && i < visited.size() && visited[i].subgrid == static_cast<int>(c.begin); ++i) {
            walked = true;
            ++passes;
            const CellRecord& f = g.cells[sg.cells_begin + cell_linear_index(fine.resolution, visited[i].ijk)];
            if (f.count == 0) continue;
            p.lists.push_back({tests, passes});
            passes = 0;
            std::tie(tests, hit) = list_iterations(gs, ray, f.begin, f.count, blocked);
        }
        // The fine walk's last pass is the step that finds it ended (none after a hit).
        p.lists.push_back({tests, walked && !hit ? passes + 1 : 0});
        // A hit ends the walk: skip the fine cells the mirror listed after it (none).
        while (i < visited.size() && visited[i].subgrid >= 0) ++i;
        lane.push_back(std::move(p));
    }
    if (pending_skip > 0) lane.push_back({pending_skip, {}});
    return lane;
}

// Lockstep passes of `lanes`: each loop runs as long as its costliest lane, and at least once
// per entry (llvmpipe runs a loop body masked where no lane needs it).
LoopPasses lockstep_passes(const std::vector<const Lane*>& lanes, bool skip_empty_coarse, bool has_fine) {
    LoopPasses p;
    std::size_t coarse = 0;
    for (const Lane* l : lanes) coarse = std::max(coarse, l->size());
    for (std::size_t j = 0; j < coarse; ++j) {
        ++p.coarse;
        int skip = 0;
        std::size_t lists = 0;
        for (const Lane* l : lanes)
            if (j < l->size()) {
                skip = std::max(skip, (*l)[j].skip);
                lists = std::max(lists, (*l)[j].lists.size());
            }
        if (skip_empty_coarse) p.skip += std::max(skip, 1);
        lists = std::max<std::size_t>(lists, 1);
        p.lists += static_cast<double>(lists);
        for (std::size_t q = 0; q < lists; ++q) {
            int tests = 0, fine = 0;
            for (const Lane* l : lanes)
                if (j < l->size() && q < (*l)[j].lists.size()) {
                    tests = std::max(tests, (*l)[j].lists[q].tests);
                    fine = std::max(fine, (*l)[j].lists[q].fine);
                }
            p.tests += std::max(tests, 1);
            if (has_fine) p.fine += std::max(fine, 1);
        }
    }
    return p;
}

void add(LoopPasses& a, const LoopPasses& b) {
    a.coarse += b.coarse;
    a.skip += b.skip;
    a.lists += b.lists;
    a.tests += b.tests;
    a.fine += b.fine;
}

void take_max(LoopPasses& a, const LoopPasses& b) {
    a.coarse = std::max(a.coarse, b.coarse);
    a.skip = std::max(a.skip, b.skip);
    a.lists = std::max(a.lists, b.lists);
    a.tests = std::max(a.tests, b.tests);
    a.fine = std::max(a.fine, b.fine);
}

void divide(LoopPasses& a, double n) {
    if (n <= 0) return;
    a.coarse /= n;
    a.skip /= n;
    a.lists /= n;
    a.tests /= n;
    a.fine /= n;
}

}  // namespace

LoopPasses lane_passes(const GridScene& gs, const ShadowRay& ray, bool skip_empty_coarse, const FocusBox* focus) {
    TraceSwitches sw;
    sw.focus = focus;
    std::vector<VisitedCell> visited;
    const bool blocked = trace_shadow_ray_cpu(gs, ray, sw, nullptr, &visited);
    LoopPasses p;
    for (const CoarsePass& c : replay(gs, ray, visited, blocked, skip_empty_coarse)) {
        p.coarse += c.lists.empty() ? 0 : 1;
        p.skip += c.skip;
        p.lists += static_cast<double>(c.lists.size());
        for (const ListPass& l : c.lists) {
            p.tests += l.tests;
            p.fine += l.fine;
        }
    }
    return p;
}

SimdModel model_simd_groups(const GridScene& gs, const std::vector<ShadowRay>& rays, std::size_t group,
                            bool skip_empty_coarse, const FocusBox* focus) {
    TraceSwitches sw;
    sw.focus = focus;
    const bool has_fine = !gs.grid.subgrids.empty();
    SimdModel m;
    std::size_t walking = 0;
    std::vector<VisitedCell> visited;
    std::vector<Lane> lanes;
    for (std::size_t begin = 0; begin < rays.size(); begin += group) {
        lanes.clear();
        for (std::size_t i = begin; i < std::min(begin + group, rays.size()); ++i) {
            visited.clear();
            const bool blocked = trace_shadow_ray_cpu(gs, rays[i], sw, nullptr, &visited);
            if (visited.empty()) continue;  // answered without a walk: the pre-pass's
            ++walking;
            for (const VisitedCell& v : visited) (v.subgrid < 0 ? m.coarse_cells_per_ray : m.fine_cells_per_ray) += 1;
            lanes.push_back(replay(gs, rays[i], visited, blocked, skip_empty_coarse));
        }
        if (lanes.empty()) continue;
        ++m.groups;
        std::vector<const Lane*> all;
        LoopPasses alone;
        for (const Lane& l : lanes) {
            all.push_back(&l);
            take_max(alone, lockstep_passes({&l}, skip_empty_coarse, has_fine));
        }
        add(m.lockstep, lockstep_passes(all, skip_empty_coarse, has_fine));
        add(m.costliest_alone, alone);
    }
    divide(m.lockstep, static_cast<double>(m.groups));
    divide(m.costliest_alone, static_cast<double>(m.groups));
    if (walking > 0) {
        m.coarse_cells_per_ray /= static_cast<double>(walking);
        m.fine_cells_per_ray /= static_cast<double>(walking);
    }
    return m;
}

}  // namespace gridshadow::bench
