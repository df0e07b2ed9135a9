// The BVH peer (Method::bvh): Embree's build flattened into conservative boxes; the CPU mirror
// finds exactly what testing every caster finds; the GPU answers and counts as the mirror does,
// also with paged textures; and a BVH whose boxes are one ulp too small is caught.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <set>

#include <fmt/format.h>

#include "bvh_build.hpp"
#include "bvh_traverse.hpp"
#include "gl_context.hpp"
#include "grid_reference.hpp"
#include "scene_textures.hpp"
#include "segment_tracer.hpp"
#include "verification_scenes.hpp"

namespace gridshadow {
namespace {

GridScene bvh_scene(const SceneGeometry& scene, const BvhBuildOptions& opt = {}) {
    GridScene gs{scene, single_cell_grid(scene), {}};
    gs.bvh = build_bvh(scene, opt);
    return gs;
}

// Every caster tested with the same watertight test.
bool brute_force(const GridScene& gs, const ShadowRay& r) {
    for (std::size_t i = 0; i < gs.scene.triangles.size(); ++i)
        if (gs.scene.caster[i] && static_cast<int>(i) != r.exclude &&
            intersect_watertight(gs.scene.triangles[i], r.origin, r.dir, 0.0f, r.t_max))
            return true;
    return false;
}

// The grids' stress segments, and segments the boxes decide at their edges: aimed at caster
// vertices (through them and ending on them), and lying in the planes of the boxes' faces.
std::vector<ShadowRay> bvh_stress_segments(const GridScene& gs, std::size_t n, uint32_t seed) {
    std::vector<ShadowRay> rays = test::stress_segments(gs, n, seed);
    std::mt19937 rng(seed);
    std::vector<std::size_t> casters;
    for (std::size_t i = 0; i < gs.scene.triangles.size(); ++i)
        if (gs.scene.caster[i]) casters.push_back(i);
    const Bounds b = caster_bounds(gs.scene);
    std::uniform_real_distribution<float> u(-0.2f, 1.2f);
    auto point = [&] { return b.lo + (b.hi - b.lo) * glm::vec3(u(rng), u(rng), u(rng)); };
    for (std::size_t i = 0; i < n / 2 && !casters.empty(); ++i) {
        const Triangle& t = gs.scene.triangles[casters[rng() % casters.size()]];
        ShadowRay r;
        r.origin = point();
        const glm::vec3 v = t[rng() % 3];
        r.dir = v - r.origin;
        r.t_max = (i % 2 == 0) ? 1.0f : 2.0f;  // ending on the vertex, or through it
        rays.push_back(r);
    }
    for (std::size_t i = 0; i < n / 2; ++i) {
        Bounds box;
        const int a = static_cast<int>(rng() % 3);
        if (gs.bvh.width() == 4) {
            const BvhNode4& node = gs.bvh.wide[rng() % gs.bvh.wide.size()];
            const int k = static_cast<int>(rng() % 4);
            if (node.count[k] == kBvhLeaf) continue;  // an empty slot
            box = {glm::vec3(node.lo_x[k], node.lo_y[k], node.lo_z[k]), glm::vec3(node.hi_x[k], node.hi_y[k], node.hi_z[k])};
        } else {
            const BvhNode& node = gs.bvh.nodes[rng() % gs.bvh.nodes.size()];
            const int k = static_cast<int>(rng() % 2);
            if (bvh_is_leaf(node, k) && bvh_leaf_size(node, k) == 0) continue;
            box = bvh_child_box(node, k);
        }
        const float plane = rng() % 2 ? box.lo[a] : box.hi[a];
        ShadowRay r;
        r.origin = point();
        glm::vec3 end = point();
        r.origin[a] = end[a] = plane;
        r.dir = end - r.origin;
        rays.push_back(r);
    }
    return rays;
}

// Every box one ulp smaller on every face: what the checks must catch.
void shrink_boxes(GridScene& gs) {
    for (BvhNode& n : gs.bvh.nodes)
        for (int k = 0; k < 2; ++k)
            for (float* axis : {n.x, n.y, n.z}) {
                axis[2 * k] = std::nextafter(axis[2 * k], INFINITY);
                axis[2 * k + 1] = std::nextafter(axis[2 * k + 1], -INFINITY);
            }
}

SceneGeometry far_teapot() {
    return test::transformed(test::verification_scene("teapot"), glm::dvec3(3e5, 1e5, -2e5), 100.0, 12.0);
}

TEST(Bvh, StructureIsConsistent) {
    for (const std::string name : {"teapot", "stadium", "touching"}) {
        for (const bool splits : {true, false}) {
            SCOPED_TRACE(name + (splits ? " with spatial splits" : " without"));
            const GridScene gs = bvh_scene(test::verification_scene(name), {.spatial_splits = splits});
            const Bvh& bvh = gs.bvh;
            std::set<uint32_t> listed;
            std::size_t leaves = 0;
            // Depth first: every inner child's two boxes lie in its slot's box.
            std::vector<std::pair<uint32_t, int>> todo{{0u, 1}};
            int deepest = 0;
            while (!todo.empty()) {
                const auto [i, depth] = todo.back();
                todo.pop_back();
                ASSERT_LT(i, bvh.nodes.size());
                deepest = std::max(deepest, depth);
                const BvhNode& n = bvh.nodes[i];
                for (int k = 0; k < 2; ++k) {
                    const Bounds box = bvh_child_box(n, k);
                    if (bvh_is_leaf(n, k)) {
                        ++leaves;
                        EXPECT_LE(bvh_leaf_size(n, k), 4u);
                        for (uint32_t r = n.child[k]; r < n.child[k] + bvh_leaf_size(n, k); ++r) {
                            const uint32_t id = bvh.references.at(r);
                            ASSERT_TRUE(gs.scene.caster.at(id));
                            listed.insert(id);
                            // Whole triangles: each in its leaf's box.
                            if (splits) continue;
                            for (const glm::vec3& v : gs.scene.triangles[id])
                                EXPECT_TRUE(glm::all(glm::lessThanEqual(box.lo, v)) && glm::all(glm::lessThanEqual(v, box.hi)));
                        }
                        continue;
                    }
                    const BvhNode& c = bvh.nodes.at(n.child[k]);
                    for (int j = 0; j < 2; ++j) {
                        if (bvh_is_leaf(c, j) && bvh_leaf_size(c, j) == 0) continue;
                        const Bounds inner = bvh_child_box(c, j);
                        EXPECT_TRUE(glm::all(glm::lessThanEqual(box.lo, inner.lo)) && glm::all(glm::lessThanEqual(inner.hi, box.hi)));
                    }
                    todo.emplace_back(n.child[k], depth + 1);
                }
            }
            EXPECT_EQ(deepest, bvh.depth);
            std::size_t casters = 0;
            for (uint8_t c : gs.scene.caster) casters += c;
            EXPECT_EQ(listed.size(), casters) << "every caster in a leaf";
            if (!splits) EXPECT_EQ(bvh.references.size(), casters) << "each once without splits";
            EXPECT_EQ(leaves, bvh.nodes.size() + 1);
        }
    }
}

TEST(Bvh, MirrorFindsWhatEveryCasterTestedFinds) {
    std::vector<std::pair<std::string, SceneGeometry>> scenes;
    for (const std::string name : {"teapot", "stadium", "touching", "slivers"}) scenes.emplace_back(name, test::verification_scene(name));
    scenes.emplace_back("teapot x100 at 3e5", far_teapot());
    for (const auto& [name, scene] : scenes) {
        for (const int width : {2, 4})
        for (const bool splits : {true, false}) {
            SCOPED_TRACE(fmt::format("{} {}-wide {}", name, width, splits ? "with spatial splits" : "without"));
            const GridScene gs = bvh_scene(scene, {.spatial_splits = splits, .width = width});
            ASSERT_EQ(gs.bvh.width(), width);
            const auto rays = bvh_stress_segments(gs, 6000, 5);
            std::size_t differ = 0, blocked = 0;
            for (const ShadowRay& r : rays) {
                const bool want = brute_force(gs, r);
                blocked += want;
                if (trace_shadow_ray_bvh_cpu(gs, r) != want && differ++ < 3)
                    ADD_FAILURE() << fmt::format("segment ({:a}, {:a}, {:a}) + t ({:a}, {:a}, {:a}), t < {:a}: every caster {}",
                                                 r.origin.x, r.origin.y, r.origin.z, r.dir.x, r.dir.y, r.dir.z, r.t_max, want);
            }
            EXPECT_EQ(differ, 0u) << "of " << rays.size();
            EXPECT_GT(blocked, rays.size() / 20);
        }
    }
}

// The check bites: boxes one ulp too small on every face lose hits.
TEST(Bvh, BoxesShrunkByOneUlpAreCaught) {
    for (const std::string name : {"touching", "stadium"}) {
        GridScene gs = bvh_scene(test::verification_scene(name));
        shrink_boxes(gs);
        const auto rays = bvh_stress_segments(gs, 6000, 5);
        std::size_t differ = 0;
        for (const ShadowRay& r : rays) differ += trace_shadow_ray_bvh_cpu(gs, r) != brute_force(gs, r);
        std::cout << "[ broken   ] " << name << ", every box one ulp smaller: " << differ << " of " << rays.size()
                  << " answers differ from every caster tested\n";
        EXPECT_GT(differ, 0u) << name;
    }
}

class BvhGpu : public ::testing::Test {
protected:
    static void SetUpTestSuite() { context_ = create_context({}); }
    static void TearDownTestSuite() { context_.reset(); }
    static inline std::unique_ptr<GlContext> context_;
};

// llvmpipe's arithmetic is IEEE, so the GPU visits the mirror's nodes and tests its triangles:
// answers and both counts equal, with one buffer per array and with 64-texel pages.
TEST_F(BvhGpu, GpuEqualsMirrorOnStressSegments) {
    for (const std::string name : {"teapot", "stadium"})
    for (const int width : {2, 4}) {
        const GridScene gs = bvh_scene(test::verification_scene(name), {.width = width});
        const auto rays = bvh_stress_segments(gs, 10000, 11);
        for (const int max_texture : {0, 64}) {
            SCOPED_TRACE(fmt::format("{} {}-wide / max texture {}", name, width, max_texture));
            TextureLimits limits = query_texture_limits();
            if (max_texture) limits = limits.capped(max_texture);
            // Without the pre-pass, which answers the segments missing the root's boxes uncounted.
            SegmentTracer gpu(gs, limits, {.counters = true, .prepass = Prepass::never});
            const auto got = gpu.trace(rays);
            const auto& counts = gpu.last_counters();
            std::size_t differ = 0, counts_differ = 0, blocked = 0;
            for (std::size_t i = 0; i < rays.size(); ++i) {
                BvhCounters c;
                const bool want = trace_shadow_ray_bvh_cpu(gs, rays[i], &c);
                blocked += want;
                differ += got[i] != (want ? 1 : 0);
                const glm::uvec2 mirror(static_cast<unsigned>(c.nodes), static_cast<unsigned>(c.triangle_tests));
                if (counts[i] != mirror && counts_differ++ < 3)
                    ADD_FAILURE() << fmt::format("segment ({:a}, {:a}, {:a}) + t ({:a}, {:a}, {:a}), t < {:a}, exclude {}: gpu {} nodes "
                                                 "{} tests, mirror {} nodes {} tests",
                                                 rays[i].origin.x, rays[i].origin.y, rays[i].origin.z, rays[i].dir.x, rays[i].dir.y,
                                                 rays[i].dir.z, rays[i].t_max, rays[i].exclude, counts[i].x, counts[i].y, mirror.x, mirror.y);
            }
            EXPECT_EQ(differ, 0u);
            EXPECT_EQ(counts_differ, 0u);
            EXPECT_GT(blocked, rays.size() / 20);
            SegmentTracer with_prepass(gs, limits, {.prepass = Prepass::always});
            EXPECT_EQ(with_prepass.trace(rays), got);
        }
    }
}

// A walk that a driver's loop cap ends answers "blocked" (emulated caps of a few iterations per
// pixel): never 0 where the mirror finds the segment blocked, and 1 for some the mirror finds
// open; the same walk answering "not blocked" at the cap is caught as holes.
TEST_F(BvhGpu, AWalkTheLoopCapEndsAnswersBlocked) {
    const GridScene gs = bvh_scene(test::verification_scene("teapot"));
    const auto rays = bvh_stress_segments(gs, 6000, 13);
    std::vector<uint8_t> mirror;
    for (const ShadowRay& r : rays) mirror.push_back(trace_shadow_ray_bvh_cpu(gs, r) ? 1 : 0);
    const std::string broken_dir = test::shader_dir_with_patch(
        "bvh_traverse.glsl", std::string(GRIDSHADOW_SOURCE_DIR) + "/tests/broken/bvh_cut_unnoticed.glsl", "bvh_cut_unnoticed");
    for (const int cap : {3, 12}) {
        SCOPED_TRACE(cap);
        SegmentTracer gpu(gs, query_texture_limits(), {.prepass = Prepass::never, .emulate_loop_cap = cap});
        const auto got = gpu.trace(rays);
        std::size_t holes = 0, cut = 0;
        for (std::size_t i = 0; i < rays.size(); ++i) {
            holes += got[i] == 0 && mirror[i] == 1;
            cut += got[i] == 1 && mirror[i] == 0;
        }
        EXPECT_EQ(holes, 0u);
        EXPECT_GT(cut, 0u) << "the cap must end some walks";
        SegmentTracer broken(gs, query_texture_limits(), {.shader_dir = broken_dir, .prepass = Prepass::never, .emulate_loop_cap = cap});
        const auto wrong = broken.trace(rays);
        std::size_t broken_holes = 0;
        for (std::size_t i = 0; i < rays.size(); ++i) broken_holes += wrong[i] == 0 && mirror[i] == 1;
        std::cout << "[ broken   ] BVH walk cut at " << cap << " iterations answered open: " << broken_holes << " of " << rays.size()
                  << " segments holes\n";
        EXPECT_GT(broken_holes, 0u);
    }
}

}  // namespace
}  // namespace gridshadow
