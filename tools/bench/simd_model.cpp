#include "simd_model.hpp"

#include <algorithm>
#include <tuple>
#include <utility>

#include "bvh_traverse.hpp"
#include "segment_box.hpp"

namespace gridshadow::bench {
namespace {

using detail::CoarsePass;
using detail::Lane;
using detail::ListPass;

// The triangle loop's passes for one lane over a list, and whether it hit: k where the k-th
// reference hits (the lane returns), n + 1 where it tests all n (the pass that finds r == end),
// 0 for an empty list (test_cell returns before the loop under GS_SKIP_EMPTY).
std::pair<int, bool> list_passes(const GridScene& gs, const ShadowRay& ray, uint32_t begin, uint32_t count, bool blocked) {
    if (count == 0) return {0, false};
    // One pass per reference tested and per cluster passed whole (list_clusters.hpp).
    const glm::vec3 inv = box_inverse(ray.dir);
    int passes = 0;
    for (uint32_t r = begin; r < begin + count; ++r) {
        ++passes;
        if (const uint32_t n = cluster_passed(gs, r, ray, inv); n > 0) {
            r += n - 1;
            continue;
        }
        const auto id = static_cast<int>(gs.grid.references[r]);
        if (blocked && id != ray.exclude &&
            intersect_watertight(gs.scene.triangles[static_cast<std::size_t>(id)], ray.origin, ray.dir, 0.0f, ray.t_max))
            return {passes, true};
    }
    return {passes + 1, false};
}

// The lane program of one ray, from the cells the CPU mirror visited (traverse.glsl's order).
Lane replay(const GridScene& gs, const ShadowRay& ray, const std::vector<VisitedCell>& visited, bool blocked,
            bool skip_empty_coarse) {
    const TwoLevelGrid& g = gs.grid;
    Lane lane;
    // Empty coarse cells passed so far: the empty-coarse loop's passes, each one's advance().
    int pending_skip = 0;
    for (std::size_t i = 0; i < visited.size();) {
        const VisitedCell& e = visited[i++];
        const CellRecord& c = g.cells[cell_linear_index(g.coarse.resolution, e.ijk)];
        if (!e.split && c.count == 0 && skip_empty_coarse) {
            ++pending_skip;
            continue;
        }
        // The loop's last pass finds this cell not empty.
        CoarsePass p{skip_empty_coarse ? pending_skip + 1 : 0, {}};
        pending_skip = 0;
        if (!e.split) {
            p.lists.push_back({list_passes(gs, ray, c.begin, c.count, blocked).first, 0});
            lane.push_back(std::move(p));
            continue;
        }
        const SubgridRecord& sg = g.subgrids[c.begin];
        const GridLevel fine = subgrid_level(sg);
        auto [tests, hit] = list_passes(gs, ray, sg.shared_begin, sg.shared_count, blocked);
        // The fine walk: the first cell located, each later one stepped to, a pass each; it
        // breaks at a cell with triangles, or in the pass whose step finds the walk ended.
        int passes = 0;
        bool walked = false;
        for (; !hit && i < visited.size() && visited[i].subgrid == static_cast<int>(c.begin); ++i) {
            walked = true;
            ++passes;
            const CellRecord& f = g.cells[sg.cells_begin + cell_linear_index(fine.resolution, visited[i].ijk)];
            if (f.count == 0) continue;
            p.lists.push_back({tests, passes});
            passes = 0;
            std::tie(tests, hit) = list_passes(gs, ray, f.begin, f.count, blocked);
        }
        p.lists.push_back({tests, walked && !hit ? passes + 1 : 0});
        lane.push_back(std::move(p));
    }
    // A walk that ends among empty coarse cells returns from the loop in its last pass.
    if (pending_skip > 0) lane.push_back({pending_skip, {}});
    return lane;
}

TraceSwitches switches(const FocusBox* focus) {
    TraceSwitches sw;
    sw.focus = focus;
    return sw;
}

// The lane of `ray`: the CPU mirror's walk (its visits left in `visited`) replayed.
Lane walk_lane(const GridScene& gs, const ShadowRay& ray, const TraceSwitches& sw, bool skip_empty_coarse,
               std::vector<VisitedCell>& visited) {
    visited.clear();
    const bool blocked = trace_shadow_ray_cpu(gs, ray, sw, nullptr, &visited);
    return replay(gs, ray, visited, blocked, skip_empty_coarse);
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

namespace detail {

Lane replay_lane(const GridScene& gs, const ShadowRay& ray, bool skip_empty_coarse, const FocusBox* focus) {
    std::vector<VisitedCell> visited;
    return walk_lane(gs, ray, switches(focus), skip_empty_coarse, visited);
}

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
        // Without sub-grids a coarse pass tests its one list, with no list loop around it.
        lists = std::max<std::size_t>(lists, 1);
        if (has_fine) p.lists += static_cast<double>(lists);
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

}  // namespace detail

LoopPasses lane_passes(const GridScene& gs, const ShadowRay& ray, bool skip_empty_coarse, const FocusBox* focus) {
    LoopPasses p;
    for (const CoarsePass& c : detail::replay_lane(gs, ray, skip_empty_coarse, focus)) {
        p.coarse += 1;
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
    const TraceSwitches sw = switches(focus);
    const bool has_fine = !gs.grid.subgrids.empty();
    SimdModel m;
    std::size_t walking = 0;
    std::vector<VisitedCell> visited;
    std::vector<Lane> lanes;
    for (std::size_t begin = 0; begin < rays.size(); begin += group) {
        lanes.clear();
        for (std::size_t i = begin; i < std::min(begin + group, rays.size()); ++i) {
            Lane lane = walk_lane(gs, rays[i], sw, skip_empty_coarse, visited);
            if (visited.empty()) continue;  // answered without a walk: the pre-pass's
            ++walking;
            for (const VisitedCell& v : visited) (v.subgrid < 0 ? m.coarse_cells_per_ray : m.fine_cells_per_ray) += 1;
            lanes.push_back(std::move(lane));
        }
        if (lanes.empty()) continue;
        ++m.groups;
        std::vector<const Lane*> all;
        LoopPasses alone;
        for (const Lane& l : lanes) {
            all.push_back(&l);
            take_max(alone, detail::lockstep_passes({&l}, skip_empty_coarse, has_fine));
        }
        add(m.lockstep, detail::lockstep_passes(all, skip_empty_coarse, has_fine));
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

std::vector<int> bvh_lane(const GridScene& gs, const ShadowRay& ray) {
    std::vector<BvhVisit> visits;
    (void)trace_shadow_ray_bvh_cpu(gs, ray, nullptr, &visits);
    std::vector<int> lane;
    for (const BvhVisit& v : visits) lane.push_back(v.hit ? v.references : v.references + 1);
    return lane;
}

BvhSimdModel model_bvh_simd_groups(const GridScene& gs, const std::vector<ShadowRay>& rays, std::size_t group) {
    BvhSimdModel m;
    const BvhNode& root = gs.bvh.nodes.at(0);
    for (std::size_t begin = 0; begin < rays.size(); begin += group) {
        std::vector<std::vector<int>> lanes;
        for (std::size_t i = begin; i < std::min(begin + group, rays.size()); ++i) {
            const ShadowRay& r = rays[i];
            const glm::vec3 inv = box_inverse(r.dir);
            bool walks = false;
            for (int k = 0; k < 2; ++k) {
                const Bounds b = bvh_child_box(root, k);
                walks = walks || segment_meets_box(b.lo, b.hi, r.origin, inv, r.t_max, nullptr);
            }
            if (walks) lanes.push_back(bvh_lane(gs, r));
        }
        if (lanes.empty()) continue;
        ++m.groups;
        std::size_t longest = 0;
        BvhLoopPasses alone;
        for (const std::vector<int>& l : lanes) {
            longest = std::max(longest, l.size());
            double tests = 0;
            for (int p : l) tests += std::max(p, 1);
            alone.nodes = std::max(alone.nodes, static_cast<double>(l.size()));
            alone.tests = std::max(alone.tests, tests);
        }
        m.lockstep.nodes += static_cast<double>(longest);
        for (std::size_t j = 0; j < longest; ++j) {
            int most = 1;
            for (const std::vector<int>& l : lanes)
                if (j < l.size()) most = std::max(most, l[j]);
            m.lockstep.tests += most;
        }
        m.costliest_alone.nodes += alone.nodes;
        m.costliest_alone.tests += alone.tests;
    }
    if (m.groups > 0) {
        const auto n = static_cast<double>(m.groups);
        m.lockstep.nodes /= n, m.lockstep.tests /= n, m.costliest_alone.nodes /= n, m.costliest_alone.tests /= n;
    }
    return m;
}

}  // namespace gridshadow::bench
