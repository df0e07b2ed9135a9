#include "refinement_step.hpp"

#include <algorithm>

namespace gridshadow {

bool share_one_point(std::span<const Triangle> tris, std::span<const uint32_t> ids) {
    for (const glm::vec3& p : tris[ids.front()]) {
        bool all = true;
        for (uint32_t id : ids) {
            const Triangle& t = tris[id];
            all = all && (t[0] == p || t[1] == p || t[2] == p);
        }
        if (all) return true;
    }
    return false;
}

StepVerdict probe_step(const GridLevel& level, float delta, std::span<const Triangle> tris,
                       std::span<const uint32_t> ids, const CandidateRanges& ranges, uint32_t budget,
                       const AssignOptions& opt) {
    const std::vector<uint32_t> candidates = candidates_per_cell(level, ranges);
    std::vector<uint32_t> full;
    for (std::size_t c = 0; c < candidates.size(); ++c)
        if (candidates[c] > budget) full.push_back(static_cast<uint32_t>(c));
    StepVerdict v;
    if (full.empty()) return v;
    std::stable_sort(full.begin(), full.end(),
                     [&](uint32_t a, uint32_t b) { return candidates[a] > candidates[b]; });
    std::vector<int32_t> slot(candidates.size(), -1);
    for (std::size_t h = 0; h < full.size(); ++h) slot[full[h]] = static_cast<int32_t>(h);
    std::vector<std::vector<uint32_t>> members(full.size());
    const glm::ivec3 res = level.resolution;
    for (std::size_t i = 0; i < ids.size(); ++i) {
        const CellRange& cr = ranges.of[i];
        if (cr.first[0] > cr.last[0]) continue;
        for (int k = cr.first[2]; k <= cr.last[2]; ++k)
            for (int j = cr.first[1]; j <= cr.last[1]; ++j)
                for (int x = cr.first[0]; x <= cr.last[0]; ++x) {
                    const int32_t h = slot[cell_linear_index(res, {x, j, k})];
                    if (h >= 0) members[static_cast<std::size_t>(h)].push_back(ids[i]);
                }
    }
    AssignCounters counters;
    for (std::size_t h = 0; h < full.size() && !v.refine; ++h) {
        const uint32_t c = full[h];
        const glm::ivec3 ijk(static_cast<int>(c % res.x), static_cast<int>((c / res.x) % res.y),
                             static_cast<int>(c / (static_cast<std::size_t>(res.x) * res.y)));
        const std::vector<uint32_t> list = cell_list(level, delta, tris, members[h], ijk, opt, counters);
        if (list.size() <= budget) continue;
        v.over = true;
        v.refine = !share_one_point(tris, list);
    }
    return v;
}

StepVerdict assess_step(const GridLevel& level, float delta, std::span<const Triangle> tris,
                        std::span<const uint32_t> ids, const CandidateRanges& ranges, uint32_t budget,
                        const AssignOptions& opt) {
    AssignCounters counters;
    const CellLists all = assign_triangles(level, delta, tris, ids, ranges, opt, counters);
    StepVerdict v;
    for (std::size_t c = 0; c + 1 < all.begin.size(); ++c) {
        if (all.count(c) <= budget) continue;
        v.over = true;
        v.refine = v.refine || !share_one_point(tris, {all.ids.data() + all.begin[c], all.count(c)});
    }
    return v;
}

}  // namespace gridshadow
