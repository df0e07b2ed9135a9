// The CPU mirror of the shader traversal: the grid walk finds exactly what testing every caster
// finds (so it never skips a cell that matters), and the cells it visits cover the segment.
#include <gtest/gtest.h>

#include <random>

#include "cpu_traverse.hpp"
#include "grid_builder.hpp"
#include "grid_reference.hpp"
#include "scene.hpp"

namespace gridshadow {
namespace {

const std::string kTeapot = std::string(GRIDSHADOW_SOURCE_DIR) + "/meshes/teapot.obj";

bool brute_force(const GridScene& gs, const ShadowRay& r) {
    for (std::size_t i = 0; i < gs.scene.triangles.size(); ++i)
        if (gs.scene.caster[i] && static_cast<int>(i) != r.exclude &&
            intersect_watertight(gs.scene.triangles[i], r.origin, r.dir, 0.0f, r.t_max))
            return true;
    return false;
}

GridScene teapot_grid(const BuildOptions& opt) {
    static const LoadedScene scene = load_scene_input(kTeapot, {});
    BuildReport report;
    return {scene.geometry, build_grid(scene.geometry, opt, report)};
}

// Segments that stress the walk: random, axis-parallel, starting exactly on cell planes and
// corners, ending inside cells, and from surface points of the scene towards lights.
std::vector<ShadowRay> segments(const GridScene& gs, std::size_t n, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const GridLevel& c = gs.grid.coarse;
    const glm::vec3 lo = c.origin, hi = cell_min_corner(c, c.resolution);
    const glm::vec3 ext = hi - lo;
    auto point = [&](float pad) { return lo - pad * ext + (1.0f + 2.0f * pad) * ext * glm::vec3(u(rng), u(rng), u(rng)); };
    std::uniform_int_distribution<int> kind(0, 5);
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
            default: b = a + (b - a) * 0.05f;  // short segments ending inside a cell
        }
        r.origin = a;
        r.dir = b - a;
        if (r.dir == glm::vec3(0.0f)) continue;
        out.push_back(r);
    }
    return out;
}

// The visited pieces are contiguous in t and each lies in its cell's box enlarged by the level's
// margin (checked in double at both ends: the boxes are convex).
void expect_covering(const GridScene& gs, const ShadowRay& r, const std::vector<VisitedCell>& v,
                     std::size_t i) {
    const TwoLevelGrid& g = gs.grid;
    for (std::size_t k = 0; k < v.size(); ++k) {
        const VisitedCell& c = v[k];
        const GridLevel level = c.subgrid < 0 ? g.coarse : subgrid_level(g.subgrids[static_cast<std::size_t>(c.subgrid)]);
        const double margin = c.subgrid < 0 ? coarse_margin(g.delta) : g.delta;
        const glm::vec3 lo = cell_min_corner(level, c.ijk), hi = cell_min_corner(level, c.ijk + 1);
        for (float t : {c.t_enter, std::max(c.t_enter, c.t_exit)}) {
            for (int a = 0; a < 3; ++a) {
                const double p = static_cast<double>(r.origin[a]) + static_cast<double>(t) * r.dir[a];
                ASSERT_GE(p, lo[a] - margin) << "segment " << i << " piece " << k << " axis " << a;
                ASSERT_LE(p, hi[a] + margin) << "segment " << i << " piece " << k << " axis " << a;
            }
        }
        if (k > 0) {
            ASSERT_EQ(c.t_enter, v[k - 1].t_exit) << "gap before piece " << k << " of segment " << i;
        }
    }
}

struct Case {
    const char* name;
    BuildOptions opt;
};

std::vector<Case> cases() {
    BuildOptions two8, two32, uni, single;
    two8.budget = 8;
    two32.budget = 32;
    uni.uniform_resolution = 20;
    single.uniform_resolution = 1;
    return {{"twolevel-8", two8}, {"twolevel-32", two32}, {"uniform-20", uni}, {"one-cell", single}};
}

TEST(CpuTraverse, GridWalkFindsExactlyWhatBruteForceFinds) {
    for (const Case& c : cases()) {
        SCOPED_TRACE(c.name);
        const GridScene gs = teapot_grid(c.opt);
        const auto rays = segments(gs, 4000, 5);
        int hits = 0;
        for (std::size_t i = 0; i < rays.size(); ++i) {
            const bool expect = brute_force(gs, rays[i]);
            hits += expect;
            std::vector<VisitedCell> visited;
            ASSERT_EQ(trace_shadow_ray_cpu(gs, rays[i], {}, nullptr, &visited), expect) << "segment " << i;
            // One cell lists every caster: nothing to cover.
            if (!expect && gs.grid.cells.size() > 1) expect_covering(gs, rays[i], visited, i);
        }
        EXPECT_GT(hits, 200);
        EXPECT_LT(hits, 3800);
    }
}

TEST(CpuTraverse, SkipSwitchesDoNotChangeAnswers) {
    BuildOptions opt;
    opt.budget = 16;
    const GridScene gs = teapot_grid(opt);
    const auto rays = segments(gs, 1500, 9);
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

// The walk is what makes it correct: a walk that stops one cell early must be caught.
TEST(CpuTraverse, DisablingTheFineLevelIsCaught) {
    BuildOptions opt;
    opt.budget = 8;
    const GridScene gs = teapot_grid(opt);
    const auto rays = segments(gs, 2000, 3);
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

TEST(RayOffset, ScalesWithMagnitude) {
    const glm::vec3 n(0.0f, 0.0f, 1.0f);
    const glm::vec3 near = offset_ray_origin(glm::vec3(0.001f, 0.0f, 0.001f), n);
    EXPECT_GT(near.z, 0.001f);
    EXPECT_LT(near.z, 0.001f + 1e-4f);
    for (float mag : {1.0f, 1e3f, 1e6f}) {
        const glm::vec3 p(mag, -mag, mag);
        const glm::vec3 q = offset_ray_origin(p, n);
        EXPECT_EQ(q.x, p.x);
        EXPECT_GT(q.z, p.z);
        EXPECT_LT((q.z - p.z) / mag, 1e-4f) << mag;  // relative: a few hundred ulps
    }
}

}  // namespace
}  // namespace gridshadow
