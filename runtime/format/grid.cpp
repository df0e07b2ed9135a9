#include "grid.hpp"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <glm/vector_relational.hpp>

namespace gridshadow {

std::size_t TwoLevelGrid::coarse_cell_count() const {
    return static_cast<std::size_t>(coarse.resolution.x) *
           static_cast<std::size_t>(coarse.resolution.y) *
           static_cast<std::size_t>(coarse.resolution.z);
}

glm::vec3 cell_min_corner(const GridLevel& level, glm::ivec3 ijk) {
    // Written per component so no compiler may contract it into an FMA (built -ffp-contract=off).
    glm::vec3 r;
    for (int a = 0; a < 3; ++a) {
        const float scaled = static_cast<float>(ijk[a]) * level.cell_size[a];
        r[a] = level.origin[a] + scaled;
    }
    return r;
}

bool geometry_beyond_grid(const GridScene& gs) {
    const glm::vec3 lo = gs.grid.coarse.origin, hi = cell_min_corner(gs.grid.coarse, gs.grid.coarse.resolution);
    for (const Triangle& t : gs.scene.triangles)
        for (const glm::vec3& v : t)
            if (glm::any(glm::lessThan(v, lo)) || glm::any(glm::greaterThan(v, hi))) return true;
    return false;
}

uint32_t pack_subgrid_resolution(glm::ivec3 res) {
    return static_cast<uint32_t>(res.x) | (static_cast<uint32_t>(res.y) << kSubgridResBits) |
           (static_cast<uint32_t>(res.z) << (2 * kSubgridResBits));
}

glm::ivec3 unpack_subgrid_resolution(uint32_t packed) {
    const uint32_t mask = (1u << kSubgridResBits) - 1u;
    return {static_cast<int>(packed & mask), static_cast<int>((packed >> kSubgridResBits) & mask),
            static_cast<int>((packed >> (2 * kSubgridResBits)) & mask)};
}

GridLevel subgrid_level(const SubgridRecord& s) {
    return GridLevel{s.origin, s.cell_size, unpack_subgrid_resolution(s.resolution_packed)};
}

Bounds caster_bounds(const SceneGeometry& scene) {
    Bounds b{glm::vec3(INFINITY), glm::vec3(-INFINITY)};
    bool any = std::find(scene.caster.begin(), scene.caster.end(), 1) != scene.caster.end();
    for (std::size_t i = 0; i < scene.triangles.size(); ++i) {
        if (any && !scene.caster[i]) continue;
        for (const glm::vec3& v : scene.triangles[i]) {
            b.lo = glm::min(b.lo, v);
            b.hi = glm::max(b.hi, v);
        }
    }
    return b;
}

TwoLevelGrid single_cell_grid(const SceneGeometry& scene) {
    TwoLevelGrid g;
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (std::size_t i = 0; i < scene.triangles.size(); ++i) {
        if (!scene.caster[i]) continue;
        g.references.push_back(static_cast<uint32_t>(i));
        for (const glm::vec3& v : scene.triangles[i]) {
            lo = glm::min(lo, v);
            hi = glm::max(hi, v);
        }
    }
    if (!g.references.empty()) {
        g.coarse.origin = lo;
        g.coarse.cell_size = glm::max(hi - lo, glm::vec3(1e-30f));
    }
    g.cells.push_back({0, static_cast<uint32_t>(g.references.size())});
    return g;
}

}  // namespace gridshadow
