#include "grid_reference.hpp"

#include "cpu_traverse.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <glm/common.hpp>

#include "degenerate.hpp"
#include "grid_builder.hpp"
#include "scene.hpp"
#include "voxelize.hpp"

namespace gridshadow::test {
namespace {

glm::ivec3 unflatten(std::size_t c, glm::ivec3 res) {
    return {static_cast<int>(c % res.x), static_cast<int>((c / res.x) % res.y),
            static_cast<int>(c / (static_cast<std::size_t>(res.x) * res.y))};
}

bool bbox_overlaps(const Triangle& tri, const Box3d& box) {
    bool overlap = true;
    for (int a = 0; a < 3; ++a)
        overlap = overlap && std::max({tri[0][a], tri[1][a], tri[2][a]}) >= box.lo[a] &&
                  std::min({tri[0][a], tri[1][a], tri[2][a]}) <= box.hi[a];
    return overlap;
}

// `skip`: sorted ids the cell need not list (a sub-grid's shared list).
void compare_cell(const SceneGeometry& scene, const TwoLevelGrid& grid, const CellRecord& cell,
                  const Box3d& box, const std::string& where, ReferenceDiff& d,
                  const std::vector<uint32_t>& skip = {}) {
    std::vector<uint32_t> listed(grid.references.begin() + cell.begin,
                                 grid.references.begin() + cell.begin + cell.count);
    std::sort(listed.begin(), listed.end());
    for (uint32_t t = 0; t < scene.triangles.size(); ++t) {
        if (!scene.caster[t] || std::binary_search(skip.begin(), skip.end(), t)) continue;
        ++d.pairs_checked;
        // A bounding box that misses the cell box proves no overlap (exact float comparisons);
        // every other pair goes to CGAL.
        const Triangle& tri = scene.triangles[t];
        const bool exact = bbox_overlaps(tri, box) && exact_triangle_box_overlap(tri, box);
        const bool in_grid = std::binary_search(listed.begin(), listed.end(), t);
        if (exact == in_grid) continue;
        (exact ? d.missing : d.extra)++;
        if (d.first_problem.empty())
            d.first_problem = fmt::format("{}: triangle {} {}", where, t,
                                          exact ? "missing" : "listed but does not touch the cell");
    }
}

}  // namespace

ReferenceDiff compare_with_exact_reference(const SceneGeometry& scene, const TwoLevelGrid& grid) {
    ReferenceDiff d;
    const std::size_t n_coarse = grid.coarse_cell_count();
    for (std::size_t c = 0; c < n_coarse; ++c) {
        const CellRecord& cell = grid.cells[c];
        const glm::ivec3 ijk = unflatten(c, grid.coarse.resolution);
        if (cell.count & kSubgridFlag) {
            const SubgridRecord& sg = grid.subgrids[cell.begin];
            const GridLevel fine = subgrid_level(sg);
            std::vector<uint32_t> shared(grid.references.begin() + sg.shared_begin,
                                         grid.references.begin() + sg.shared_begin + sg.shared_count);
            std::sort(shared.begin(), shared.end());
            // The shared list: only triangles that touch the coarse cell.
            const Box3d coarse_box = enlarged_cell_box(grid.coarse, ijk, coarse_margin(grid.delta));
            for (uint32_t t : shared) {
                ++d.pairs_checked;
                if (scene.caster[t] && exact_triangle_box_overlap(scene.triangles[t], coarse_box)) continue;
                ++d.extra;
                if (d.first_problem.empty())
                    d.first_problem = fmt::format("coarse cell {}: shared triangle {} does not touch the cell", c, t);
            }
            // Every other triangle touching the cell (enlarged by delta, as whole-cell fine
            // cells would cover it) lies, clipped to that box, inside the fine cells' box
            // enlarged by delta; the fine cells then list it exactly where it is.
            const Box3d cell_box = enlarged_cell_box(grid.coarse, ijk, grid.delta);
            const glm::vec3 flo = fine.origin, fhi = cell_min_corner(fine, fine.resolution);
            for (uint32_t t = 0; t < scene.triangles.size(); ++t) {
                if (!scene.caster[t] || std::binary_search(shared.begin(), shared.end(), t)) continue;
                const Triangle& tri = scene.triangles[t];
                if (!bbox_overlaps(tri, cell_box) || !exact_triangle_box_overlap(tri, cell_box)) continue;
                ++d.pairs_checked;
                bool inside = true;
                for (int a = 0; a < 3; ++a) {
                    const double lo = std::max<double>(std::min({tri[0][a], tri[1][a], tri[2][a]}), cell_box.lo[a]);
                    const double hi = std::min<double>(std::max({tri[0][a], tri[1][a], tri[2][a]}), cell_box.hi[a]);
                    // The box's far plane is origin + res * size in float, a few ulps off the
                    // cell's (so were whole-cell sub-grids'): 4 ulps of slack, far below delta.
                    const double ulps4 = std::ldexp(std::max(std::abs(flo[a]), std::abs(fhi[a])), -21);
                    inside = inside && lo >= double{flo[a]} - grid.delta - ulps4 &&
                             hi <= double{fhi[a]} + grid.delta + ulps4;
                }
                if (inside) continue;
                ++d.missing;
                if (d.first_problem.empty())
                    d.first_problem = fmt::format("coarse cell {}: triangle {} reaches outside the sub-grid's box "
                                                  "[{}, {}, {}]..[{}, {}, {}] (shared {})", c, t, flo.x, flo.y, flo.z,
                                                  fhi.x, fhi.y, fhi.z, shared.size());
            }
            const std::size_t n_fine = static_cast<std::size_t>(fine.resolution.x) *
                                       fine.resolution.y * fine.resolution.z;
            for (std::size_t f = 0; f < n_fine; ++f)
                compare_cell(scene, grid, grid.cells[sg.cells_begin + f],
                             enlarged_cell_box(fine, unflatten(f, fine.resolution), grid.delta),
                             fmt::format("coarse cell {} fine cell {}", c, f), d, shared);
        } else {
            compare_cell(scene, grid, cell,
                         enlarged_cell_box(grid.coarse, ijk, coarse_margin(grid.delta)),
                         fmt::format("coarse cell {}", c), d);
        }
    }
    return d;
}

std::vector<Triangle> random_triangles(std::mt19937& rng, std::size_t n, glm::vec3 lo, glm::vec3 hi,
                                       float max_size) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<Triangle> out;
    while (out.size() < n) {
        const glm::vec3 c = lo + (hi - lo) * glm::vec3(u(rng), u(rng), u(rng));
        Triangle t;
        for (glm::vec3& v : t) {
            v = c + max_size * (glm::vec3(u(rng), u(rng), u(rng)) - 0.5f);
            v = glm::clamp(v, lo, hi);
        }
        if (!is_exactly_degenerate(t)) out.push_back(t);
    }
    return out;
}

std::vector<Triangle> adversarial_triangles(std::mt19937& rng, const GridLevel& level,
                                            std::size_t n_each, glm::vec3 lo, glm::vec3 hi) {
    std::uniform_int_distribution<int> axis(0, 2);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    auto plane = [&](int a) {  // an interior cell plane, exactly as the grid computes it
        std::uniform_int_distribution<int> i(1, std::max(1, level.resolution[a] - 1));
        glm::ivec3 ijk(0);
        ijk[a] = i(rng);
        return cell_min_corner(level, ijk)[a];
    };
    auto corner = [&]() {  // an interior cell corner
        glm::vec3 p;
        for (int a = 0; a < 3; ++a) p[a] = plane(a);
        return p;
    };
    auto inside = [&]() { return lo + (hi - lo) * glm::vec3(u(rng), u(rng), u(rng)); };
    const glm::vec3 cs = level.cell_size;
    std::vector<Triangle> out;
    auto add = [&](Triangle t) {
        for (glm::vec3& v : t) v = glm::clamp(v, lo, hi);
        if (!is_exactly_degenerate(t)) out.push_back(t);
    };
    for (std::size_t k = 0; k < n_each; ++k) {
        {  // lying exactly in a cell plane
            const int a = axis(rng);
            const float x = plane(a);
            Triangle t{inside(), inside(), inside()};
            for (glm::vec3& v : t) v[a] = x;
            // shrink towards the first vertex so it spans a few cells, not the whole grid
            for (int i = 1; i < 3; ++i) t[i] = t[0] + (t[i] - t[0]) * 0.2f;
            for (glm::vec3& v : t) v[a] = x;
            add(t);
        }
        {  // touching a cell corner with one vertex, the rest away from it
            const glm::vec3 p = corner();
            add({p, p + cs * glm::vec3(0.3f, 0.1f, 0.05f), p + cs * glm::vec3(0.1f, 0.4f, 0.2f)});
            add({p, p - cs * glm::vec3(0.3f, 0.1f, 0.05f), p - cs * glm::vec3(0.1f, 0.4f, 0.2f)});
        }
        {  // an edge lying along a cell edge line
            const glm::vec3 p = corner();
            const int a = axis(rng);
            glm::vec3 q = p;
            q[a] += cs[a] * 0.7f;
            glm::vec3 r = p + cs * 0.3f;
            r[a] = p[a];
            add({p, q, r});
        }
        {  // sliver: long and very thin
            const glm::vec3 p = inside();
            const glm::vec3 d = cs * glm::vec3(3.1f, 1.7f, 2.3f);
            add({p, p + d, p + d + glm::vec3(cs.x * 1e-5f, 0.0f, 0.0f)});
        }
        {  // tiny
            const glm::vec3 p = inside();
            add({p, p + cs * glm::vec3(1e-4f, 0, 0), p + cs * glm::vec3(0, 1e-4f, 1e-5f)});
        }
    }
    // huge: across the whole level
    add({lo, glm::vec3(hi.x, lo.y, hi.z), glm::vec3(lo.x, hi.y, 0.5f * (lo.z + hi.z))});
    add({glm::vec3(hi.x, hi.y, lo.z), glm::vec3(lo.x, 0.3f * (lo.y + hi.y), hi.z), hi});
    return out;
}

// Segments that stress the walk: random, axis-parallel, starting exactly on cell planes and
// corners, ending inside cells, and from surface points of the scene towards lights.
std::vector<ShadowRay> stress_segments(const GridScene& gs, std::size_t n, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const GridLevel& c = gs.grid.coarse;
    const glm::vec3 lo = c.origin, hi = cell_min_corner(c, c.resolution);
    const glm::vec3 ext = hi - lo;
    auto point = [&](float pad) { return lo - pad * ext + (1.0f + 2.0f * pad) * ext * glm::vec3(u(rng), u(rng), u(rng)); };
    std::uniform_int_distribution<int> kind(0, 6);
    std::vector<ShadowRay> out;
    while (out.size() < n) {
        ShadowRay r;
        glm::vec3 a = point(0.2f), b = point(0.2f);
        switch (kind(rng)) {
            case 0: break;
            case 1: {  // axis-parallel
                const int ax = static_cast<int>(rng() % 3);
                b = a;
                b[ax] = point(0.2f)[ax];
                break;
            }
            case 2: {  // start on a coarse cell corner
                for (int ax = 0; ax < 3; ++ax) a[ax] = cell_min_corner(c, glm::ivec3(static_cast<int>(rng() % (c.resolution[ax] + 1))))[ax];
                break;
            }
            case 3: {  // two axes fixed on cell planes: runs along a cell edge line
                const int ax = static_cast<int>(rng() % 3);
                for (int k = 0; k < 3; ++k) {
                    if (k == ax) continue;
                    a[k] = b[k] = cell_min_corner(c, glm::ivec3(static_cast<int>(rng() % (c.resolution[k] + 1))))[k];
                }
                break;
            }
            case 4: {  // from a point on a caster towards a light above
                const std::size_t t = rng() % gs.scene.triangles.size();
                const Triangle& tri = gs.scene.triangles[t];
                float w0 = u(rng), w1 = u(rng);
                if (w0 + w1 > 1.0f) { w0 = 1.0f - w0; w1 = 1.0f - w1; }
                a = tri[0] + w0 * (tri[1] - tri[0]) + w1 * (tri[2] - tri[0]);
                b = glm::vec3(lo.x + ext.x * u(rng), lo.y + ext.y * u(rng), hi.z + ext.z * 2.0f * u(rng));
                r.exclude = static_cast<int>(t);
                break;
            }
            case 6: {  // axis-parallel along a cell edge line, an ulp off its planes either way
                const int ax = static_cast<int>(rng() % 3);
                for (int k = 0; k < 3; ++k) {
                    if (k == ax) continue;
                    const float x = cell_min_corner(c, glm::ivec3(static_cast<int>(rng() % (c.resolution[k] + 1))))[k];
                    a[k] = b[k] = std::nextafter(x, (rng() & 1) ? INFINITY : -INFINITY);
                }
                break;
            }
            default: b = a + (b - a) * 0.05f;  // short segments ending inside a cell
        }
        r.origin = a;
        r.dir = b - a;
        if (r.dir == glm::vec3(0.0f)) continue;
        out.push_back(r);
    }
    return out;
}

SceneGeometry caster_scene(std::vector<Triangle> tris) {
    SceneGeometry s;
    s.caster.assign(tris.size(), 1);
    s.triangles = std::move(tris);
    return s;
}

const SceneGeometry& teapot_stadium() {
    static const SceneGeometry scene = [] {
        LoadedScene s = load_scene_input(std::string(GRIDSHADOW_SOURCE_DIR) + "/meshes/teapot.obj", {});
        s.geometry.triangles.resize(s.geometry.triangles.size() - 2);  // the receiving ground
        s.geometry.caster.resize(s.geometry.triangles.size());
        GroundSpec g;
        g.size = 20.0f;
        g.caster = true;
        add_ground_plane(s, g);
        return s.geometry;
    }();
    return scene;
}

}  // namespace gridshadow::test
