#include "broken_overlap.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace gridshadow::test {

bool float_triangle_box_overlap(const Triangle& t, glm::vec3 lo, glm::vec3 hi) {
    const glm::vec3 c = 0.5f * (lo + hi), h = 0.5f * (hi - lo);
    const glm::vec3 v[3] = {t[0] - c, t[1] - c, t[2] - c};
    const glm::vec3 e[3] = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
    for (int a = 0; a < 3; ++a) {
        const float mn = std::min({v[0][a], v[1][a], v[2][a]}), mx = std::max({v[0][a], v[1][a], v[2][a]});
        if (mn > h[a] || mx < -h[a]) return false;
    }
    auto separated = [&](glm::vec3 axis) {
        const float p0 = glm::dot(axis, v[0]), p1 = glm::dot(axis, v[1]), p2 = glm::dot(axis, v[2]);
        const float r = h.x * std::abs(axis.x) + h.y * std::abs(axis.y) + h.z * std::abs(axis.z);
        return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
    };
    for (const glm::vec3& edge : e)
        for (int a = 0; a < 3; ++a) {
            glm::vec3 unit(0.0f);
            unit[a] = 1.0f;
            if (separated(glm::cross(unit, edge))) return false;
        }
    return !separated(glm::cross(e[0], e[1]));
}

TwoLevelGrid rebuild_with_float_overlap(const SceneGeometry& scene, const TwoLevelGrid& reference) {
    TwoLevelGrid g = reference;
    g.references.clear();
    auto fill = [&](CellRecord& cell, const GridLevel& level, glm::ivec3 ijk) {
        const glm::vec3 lo = cell_min_corner(level, ijk), hi = cell_min_corner(level, ijk + 1);
        cell.begin = static_cast<uint32_t>(g.references.size());
        for (uint32_t i = 0; i < scene.triangles.size(); ++i)
            if (scene.caster[i] && float_triangle_box_overlap(scene.triangles[i], lo, hi))
                g.references.push_back(i);
        cell.count = static_cast<uint32_t>(g.references.size()) - cell.begin;
    };
    auto each_cell = [](glm::ivec3 res, auto&& f) {
        for (int k = 0; k < res.z; ++k)
            for (int j = 0; j < res.y; ++j)
                for (int i = 0; i < res.x; ++i) f(glm::ivec3(i, j, k));
    };
    each_cell(g.coarse.resolution, [&](glm::ivec3 ijk) {
        CellRecord& cell = g.cells[cell_linear_index(g.coarse.resolution, ijk)];
        if (cell.count & kSubgridFlag) {
            const SubgridRecord& sg = g.subgrids[cell.begin];
            const GridLevel fine = subgrid_level(sg);
            each_cell(fine.resolution, [&](glm::ivec3 f) {
                fill(g.cells[sg.cells_begin + cell_linear_index(fine.resolution, f)], fine, f);
            });
        } else {
            fill(cell, g.coarse, ijk);
        }
    });
    return g;
}

}  // namespace gridshadow::test
