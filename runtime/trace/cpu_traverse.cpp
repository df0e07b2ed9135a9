#include "cpu_traverse.hpp"

#include "empty_reach.hpp"
#include "focus_box.hpp"
#include "list_clusters.hpp"
#include "segment_box.hpp"
#include "triangle_plane.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace gridshadow {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Call sites of the quotients the walk computes, for DivisionError's scattered mode.
enum DivisionSite : uint32_t { kSiteInverse = 0, kSiteLocate = 3, kSiteInverseSize = 6, kSiteShear = 9 };

// 1/d with zero components replaced by +-1e-30 first: huge but finite reciprocals keep every t
// finite and ordered (docs/design.md §2 C2: safe reciprocals).
float safe_inv(float d, const DivisionError& division, uint32_t site) {
    return division.divide(1.0f, std::abs(d) > 1e-30f ? d : std::copysign(1e-30f, d), site);
}

// Narrows [t0, t1] to where o + t * dir (inv: its safe reciprocals) is inside the box [lo, hi]:
// the slab expressions of traverse.glsl's box clips (grid box, sub-grid box, focus box).
void clip_to_box(glm::vec3 lo, glm::vec3 hi, glm::vec3 o, glm::vec3 inv, float& t0, float& t1) {
    for (int a = 0; a < 3; ++a) {
        const float s0 = (lo[a] - o[a]) * inv[a], s1 = (hi[a] - o[a]) * inv[a];
        t0 = std::max(t0, std::min(s0, s1));
        t1 = std::min(t1, std::max(s0, s1));
    }
}

// Plane k of axis a of a level: the same expression as cell_min_corner.
float plane(const GridLevel& l, int a, int k) {
    const float scaled = static_cast<float>(k) * l.cell_size[a];
    return l.origin[a] + scaled;
}

struct Walk {
    const GridScene& gs;
    const ShadowRay& ray;
    const TraceSwitches& sw;
    TraceCounters* counters;
    std::vector<VisitedCell>* visited;
    glm::vec3 inv;
    glm::vec3 box_inv;  // the clusters' box test's reciprocal (segment_box.hpp)
    glm::ivec3 step;

    bool test_cell(const CellRecord& c) {
        if (sw.skip_empty && c.count == 0) return false;
        for (uint32_t r = c.begin; r < c.begin + c.count; ++r) {
            // A cluster whose box the segment misses is passed whole (traverse.glsl's test_cell).
            if (const uint32_t n = cluster_passed(gs, r, ray, box_inv); n > 0) {
                r += n - 1;
                continue;
            }
            const auto id = static_cast<int>(gs.grid.references[r]);
            if (id == ray.exclude) continue;
            if (counters) ++counters->triangle_tests;
            if (intersect_watertight(gs.scene.triangles[static_cast<std::size_t>(id)], ray.origin,
                                     ray.dir, 0.0f, ray.t_max, sw.division))
                return true;
        }
        return false;
    }

    // How far the walk jumps from cell `i` of g.cells (traverse.glsl's jump_radius).
    int jump_radius(std::size_t i) const {
        return sw.skip_empty && sw.jump_empty ? empty_jump_radius(gs.grid, i) : 0;
    }

    float exit_plane_t(const GridLevel& level, int a, int k) const {
        return (plane(level, a, k + (step[a] > 0 ? 1 : 0)) - ray.origin[a]) * inv[a];
    }

    // 3D-DDA over `level` for t in [t_begin, t_end]. `leaf(ijk, t0, t1)` returns -1 on a hit,
    // else the radius r of the cube of empty cells around ijk the walk may jump over (0: one
    // step). The jump is traverse.glsl's advance(): leave the cube (clamped to the level)
    // through its first exit plane, the other axes' cells located there and kept in the cube.
    template <class Leaf>
    bool dda(const GridLevel& level, float t_begin, float t_end, int* steps, Leaf&& leaf) {
        const glm::ivec3 res = level.resolution;
        glm::ivec3 cell;
        glm::vec3 t_next;
        for (int a = 0; a < 3; ++a) {
            const float scaled = t_begin * ray.dir[a];
            const float p = ray.origin[a] + scaled;
            const float rel = sw.division.divide(p - level.origin[a], level.cell_size[a], kSiteLocate + a);
            // Clamped as a float, as the shader does: converting a float outside int's range
            // is undefined (found by fuzz_gsg under UBSan: a segment far outside the grid).
            // fmax/fmin take NaN to the bound, as GLSL's clamp does on IEEE hardware.
            cell[a] = static_cast<int>(
                std::fmin(std::fmax(std::floor(rel), 0.0f), static_cast<float>(res[a] - 1)));
        }
        // Exit t from the absolute plane, never by accumulating deltas (no drift).
        for (int a = 0; a < 3; ++a) t_next[a] = step[a] == 0 ? kInf : exit_plane_t(level, a, cell[a]);
        float t = t_begin;
        glm::vec3 inv_size;  // where a jump lands, as advance()
        for (int a = 0; a < 3; ++a) inv_size[a] = sw.division.divide(1.0f, level.cell_size[a], kSiteInverseSize + a);
        const int max_steps = res.x + res.y + res.z + 3;
        for (int i = 0; i < max_steps; ++i) {
            if (steps) ++*steps;
            const float t_exit = std::min({t_next.x, t_next.y, t_next.z, t_end});
            const int r = leaf(cell, t, t_exit);
            if (r < 0) return true;
            // The cube's far cell per axis, and where the ray leaves it (r = 0: t_next itself).
            glm::ivec3 far = cell;
            glm::vec3 t_far = t_next;
            if (r > 0)
                for (int a = 0; a < 3; ++a) {
                    if (step[a] == 0) continue;
                    far[a] = std::clamp(cell[a] + step[a] * r, 0, res[a] - 1);
                    t_far[a] = exit_plane_t(level, a, far[a]);
                }
            const int a = t_far.x <= t_far.y ? (t_far.x <= t_far.z ? 0 : 2) : (t_far.y <= t_far.z ? 1 : 2);
            const float t_leave = t_far[a];
            if (r > 0 && visited && !visited->empty()) {
                visited->back().jump = r;
                visited->back().t_exit = std::min(t_leave, t_end);
            }
            if (std::min(t_leave, t_end) >= t_end) break;
            if (r > 0)
                for (int b = 0; b < 3; ++b) {
                    if (b == a || step[b] == 0) continue;
                    const float scaled = t_leave * ray.dir[b];
                    const float p = ray.origin[b] + scaled;
                    const float rel = (p - level.origin[b]) * inv_size[b];
                    const auto lo = static_cast<float>(std::min(cell[b], far[b])), hi = static_cast<float>(std::max(cell[b], far[b]));
                    cell[b] = static_cast<int>(std::fmin(std::fmax(std::floor(rel), lo), hi));
                    t_next[b] = exit_plane_t(level, b, cell[b]);
                }
            cell[a] = far[a] + step[a];
            if (cell[a] < 0 || cell[a] >= res[a]) break;
            t = t_leave;
            t_next[a] = step[a] == 0 ? kInf : exit_plane_t(level, a, cell[a]);
        }
        return false;
    }
};

}  // namespace

float scene_diagonal(const SceneGeometry& scene) {
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (const Triangle& t : scene.triangles)
        for (const glm::vec3& v : t) {
            lo = glm::min(lo, v);
            hi = glm::max(hi, v);
        }
    const float d = scene.triangles.empty() ? 1.0f : std::sqrt((hi.x - lo.x) * (hi.x - lo.x) + (hi.y - lo.y) * (hi.y - lo.y) + (hi.z - lo.z) * (hi.z - lo.z));
    return d > 0.0f && std::isfinite(d) ? d : 1.0f;
}

bool intersect_watertight(const Triangle& tri, glm::vec3 o, glm::vec3 d, float t_min, float t_max) {
    return intersect_watertight(tri, o, d, t_min, t_max, DivisionError{});
}

bool intersect_watertight(const Triangle& tri, glm::vec3 o, glm::vec3 d, float t_min, float t_max,
                          const DivisionError& division) {
    const glm::vec3 ad = glm::abs(d);
    const int kz = ad.x > ad.y ? (ad.x > ad.z ? 0 : 2) : (ad.y > ad.z ? 1 : 2);
    int kx = kz == 2 ? 0 : kz + 1;
    int ky = kx == 2 ? 0 : kx + 1;
    if (d[kz] < 0.0f) std::swap(kx, ky);  // keep the winding
    const float sx = division.divide(d[kx], d[kz], kSiteShear), sy = division.divide(d[ky], d[kz], kSiteShear + 1),
                sz = division.divide(1.0f, d[kz], kSiteShear + 2);
    const glm::vec3 a = tri[0] - o, b = tri[1] - o, c = tri[2] - o;
    const float ax = a[kx] - sx * a[kz], ay = a[ky] - sy * a[kz];
    const float bx = b[kx] - sx * b[kz], by = b[ky] - sy * b[kz];
    const float cx = c[kx] - sx * c[kz], cy = c[ky] - sy * c[kz];
    // Edge functions: an edge shared by two triangles gives exactly opposite values in both, so
    // a ray through the edge (U = 0) is inside at least one of them. Zero counts as inside.
    const float cxby = cx * by, cybx = cy * bx;
    const float axcy = ax * cy, aycx = ay * cx;
    const float bxay = bx * ay, byax = by * ax;
    const float u = cxby - cybx, v = axcy - aycx, w = bxay - byax;
    if ((u < 0.0f || v < 0.0f || w < 0.0f) && (u > 0.0f || v > 0.0f || w > 0.0f)) return false;
    float det = u + v + w;
    if (det == 0.0f) return false;
    const float az = sz * a[kz], bz = sz * b[kz], cz = sz * c[kz];
    const float uaz = u * az, vbz = v * bz, wcz = w * cz;
    float t = uaz + vbz + wcz;
    if (det < 0.0f) {
        t = -t;
        det = -det;
    }
    return t > t_min * det && t < t_max * det;
}

uint32_t cluster_passed(const GridScene& gs, uint32_t r, const ShadowRay& ray, glm::vec3 box_inv) {
    const ListCluster* c = cluster_at(gs.grid, r);
    if (!c) return 0;
    return segment_meets_box(c->box.lo, c->box.hi, ray.origin, box_inv, ray.t_max, nullptr) ? 0u : c->size;
}

bool trace_shadow_ray_cpu(const GridScene& gs, const ShadowRay& ray, const TraceSwitches& sw,
                          TraceCounters* counters, std::vector<VisitedCell>* visited) {
    const TwoLevelGrid& g = gs.grid;
    Walk w{gs, ray, sw, counters, visited, {}, box_inverse(ray.dir), {}};
    for (int a = 0; a < 3; ++a) {
        w.inv[a] = safe_inv(ray.dir[a], sw.division, kSiteInverse + a);
        w.step[a] = ray.dir[a] > 0.0f ? 1 : (ray.dir[a] < 0.0f ? -1 : 0);
    }
    // A scene that is one cell: a plain loop, no walk.
    if (g.cells.size() == 1 && g.subgrids.empty()) {
        if (visited) visited->push_back({-1, glm::ivec3(0), 0.0f, ray.t_max});
        if (counters) ++counters->coarse_steps;  // the one cell, as the shader counts it
        return w.test_cell(g.cells[0]);
    }
    // The walk must start where the segment enters the grid; clipping also stops it where the
    // segment leaves, and a segment that misses the grid box costs nothing.
    float t_enter = 0.0f, t_exit = ray.t_max, t_box_exit = ray.t_max;
    clip_to_box(g.coarse.origin, cell_min_corner(g.coarse, g.coarse.resolution), ray.origin, w.inv, t_enter, t_box_exit);
    if (sw.clip_to_grid) {
        if (t_enter > t_box_exit) return false;
        t_exit = t_box_exit;
    }
    if (sw.focus) {
        // shadow_ray_needs_walk() in traverse.glsl: the same expressions.
        float f_in = 0.0f, f_out = ray.t_max;
        clip_to_box(sw.focus->lo - g.delta, sw.focus->hi + g.delta, ray.origin, w.inv, f_in, f_out);
        if (f_in > f_out) {
            bool blocked = false;
            for (uint32_t id : sw.focus->big) {
                if (static_cast<int>(id) == ray.exclude) continue;
                if (counters) ++counters->triangle_tests;
                blocked = intersect_watertight(gs.scene.triangles[id], ray.origin, ray.dir, 0.0f, ray.t_max, sw.division) ||
                          blocked;
            }
            return blocked;
        }
    }
    return w.dda(g.coarse, t_enter, t_exit, counters ? &counters->coarse_steps : nullptr,
                 [&](glm::ivec3 ijk, float t0, float t1) {
                     const std::size_t ci = cell_linear_index(g.coarse.resolution, ijk);
                     const CellRecord& c = g.cells[ci];
                     if (!(c.count & kSubgridFlag)) {
                         if (visited) visited->push_back({-1, ijk, t0, t1});
                         return w.test_cell(c) ? -1 : w.jump_radius(ci);
                     }
                     if (visited) visited->push_back({-1, ijk, t0, t1, true});
                     if (!sw.use_fine) return 0;
                     const SubgridRecord& sg = g.subgrids[c.begin];
                     if (w.test_cell({sg.shared_begin, sg.shared_count})) return -1;
                     const GridLevel fine = subgrid_level(sg);
                     const int s = static_cast<int>(c.begin);
                     // Only where the segment crosses the box the fine cells tile, enlarged
                     // by the fine margin (as traverse.glsl).
                     clip_to_box(fine.origin - g.delta, cell_min_corner(fine, fine.resolution) + g.delta, ray.origin,
                                 w.inv, t0, t1);
                     if (t0 > t1) return 0;
                     const bool hit = w.dda(fine, t0, t1, counters ? &counters->fine_steps : nullptr,
                                            [&](glm::ivec3 f, float f0, float f1) {
                                                if (visited) visited->push_back({s, f, f0, f1});
                                                const std::size_t fi = sg.cells_begin + cell_linear_index(fine.resolution, f);
                                                return w.test_cell(g.cells[fi]) ? -1 : w.jump_radius(fi);
                                            });
                     return hit ? -1 : 0;
                 });
}

}  // namespace gridshadow
