// Offscreen (OSMesa) tests of the GLSL runtime: the GPU traversal equals the CPU mirror on
// thousands of segments, exact methods and texture limits agree pixel for pixel, and the
// teapot's shadow lies where the light puts it.
#include <gtest/gtest.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <random>

#include "cpu_traverse.hpp"
#include "empty_reach.hpp"
#include "focus_box.hpp"
#include "gl_context.hpp"
#include "grid_builder.hpp"
#include "list_clusters.hpp"
#include "loop_cap.hpp"
#include "grid_reference.hpp"
#include "gltf_writer.hpp"
#include "render_inputs.hpp"
#include "resume_passes.hpp"
#include "scene_packing.hpp"
#include "scene_textures.hpp"
#include "segment_tracer.hpp"
#include "shadow_renderer.hpp"
#include "verification_scenes.hpp"
#include "walk_variant.hpp"

namespace gridshadow {
namespace {

const std::string kTeapot = std::string(GRIDSHADOW_SOURCE_DIR) + "/meshes/teapot.obj";
const std::string kFiveCubes = std::string(GRIDSHADOW_SOURCE_DIR) + "/meshes/five_cubes.json";
const std::string kBroken = std::string(GRIDSHADOW_SOURCE_DIR) + "/tests/broken/";
const std::string kRoofStadium = std::string(GRIDSHADOW_SOURCE_DIR) + "/tests/scenes/roof_stadium.json";

class Render : public ::testing::Test {
protected:
    static void SetUpTestSuite() { context_ = create_context({}); }
    static void TearDownTestSuite() { context_.reset(); }
    static TextureLimits limits(int max_texture_size) {
        const TextureLimits l = query_texture_limits();
        return max_texture_size ? l.capped(max_texture_size) : l;
    }
    static inline std::unique_ptr<GlContext> context_;
};

PreparedScene prepared(const std::string& input, Method method, std::optional<uint32_t> budget = {},
                       int uniform_res = 20) {
    GridRequest r;
    r.method = method;
    r.budget = budget;
    r.uniform_resolution = uniform_res;
    return prepare_scene(input, r);
}

FrameImages render(const PreparedScene& p, Method method, int size, int max_texture_size,
                   std::optional<Light> light = {}, bool positions = false,
                   void (*tweak)(RenderSettings&) = nullptr) {
    RenderSettings rs;
    rs.width = rs.height = size;
    rs.method = method;
    rs.camera = frame_camera(p.grid.caster_bounds(), 1.0f);
    rs.light = light ? *light : default_light(p.grid.caster_bounds());
    if (tweak) tweak(rs);
    const TextureLimits l = max_texture_size ? query_texture_limits().capped(max_texture_size)
                                             : query_texture_limits();
    ShadowRenderer r(p.gs(), l, rs);
    (void)r.render(positions);
    return r.read_back(positions);
}

std::size_t count(const std::vector<uint8_t>& v, uint8_t value) {
    return static_cast<std::size_t>(std::count(v.begin(), v.end(), value));
}

TEST_F(Render, GpuTraversalEqualsCpuMirrorOnSegments) {
    struct Case {
        Method method;
        std::optional<uint32_t> budget;
        int max_texture_size;
    };
    for (const Case& c : {Case{Method::twolevel, 8u, 0}, Case{Method::twolevel, 8u, 64},
                          Case{Method::twolevel, 32u, 0}, Case{Method::uniform, {}, 64},
                          Case{Method::brute, {}, 0}}) {
        SCOPED_TRACE(::testing::Message() << method_name(c.method) << " budget "
                                          << (c.budget ? *c.budget : 0) << " max " << c.max_texture_size);
        const PreparedScene p = prepared(kTeapot, c.method, c.budget);
        const auto rays = test::stress_segments(p.gs(), c.method == Method::brute ? 3000 : 20000, 17);
        // With and without the pre-pass that answers the segments missing the grid box.
        for (const Prepass pre : {Prepass::always, Prepass::never}) {
            SCOPED_TRACE(pre == Prepass::always ? "pre-pass" : "one pass");
            SegmentTracer gpu(p.gs(), limits(c.max_texture_size), {.prepass = pre});
            const std::vector<uint8_t> got = gpu.trace(rays);
            ASSERT_EQ(got.size(), rays.size());
            std::size_t blocked = 0, differ = 0;
            for (std::size_t i = 0; i < rays.size(); ++i) {
                const bool cpu = trace_shadow_ray_cpu(p.gs(), rays[i]);
                blocked += cpu;
                if (got[i] != (cpu ? 1 : 0) && differ++ < 5)
                    ADD_FAILURE() << "segment " << i << ": gpu " << int(got[i]) << " cpu " << cpu;
            }
            EXPECT_EQ(differ, 0u);
            EXPECT_GT(blocked, rays.size() / 20);
        }
    }
}

// The lists' clusters (list_clusters.hpp) pass only what their boxes exclude: the GPU equals the
// mirror above with them, and every cluster box one ulp smaller makes answers differ, on segments
// that lie in the boxes' faces.
TEST_F(Render, ClusterBoxesOneUlpSmallAreCaught) {
    const std::string dir = test::shader_dir_with_patch("traverse.glsl", kBroken + "traverse_cluster_box_one_ulp_small.glsl",
                                                        "cluster_box_one_ulp_small");
    std::size_t caught = 0;
    for (const std::string& mesh : {kTeapot, std::string(GRIDSHADOW_SOURCE_DIR) + "/meshes/room.glb"}) {
        const PreparedScene p = prepared(mesh, Method::twolevel, 32u);
        ASSERT_FALSE(p.gs().grid.cluster.empty());
        const GridScene& gs = p.gs();
        std::vector<ShadowRay> rays;
        std::mt19937 rng(53);
        const Bounds all = gs.grid.cluster.empty() ? Bounds{} : caster_bounds(gs.scene);
        std::uniform_real_distribution<float> u(-0.1f, 1.1f);
        while (rays.size() < 20000) {
            const Bounds b = gs.grid.clusters[rng() % gs.grid.clusters.size()].box;
            const int a = static_cast<int>(rng() % 3);
            ShadowRay s;
            s.origin = all.lo + (all.hi - all.lo) * glm::vec3(u(rng), u(rng), u(rng));
            glm::vec3 end = all.lo + (all.hi - all.lo) * glm::vec3(u(rng), u(rng), u(rng));
            s.origin[a] = end[a] = rng() % 2 ? b.lo[a] : b.hi[a];
            s.dir = end - s.origin;
            rays.push_back(s);
        }
        // The product on the same segments: GPU = mirror = every caster tested.
        SegmentTracer gpu(p.gs(), limits(0));
        const std::vector<uint8_t> want = gpu.trace(rays);
        std::size_t wrong = 0;
        for (std::size_t i = 0; i < rays.size(); ++i) {
            const bool mirror = trace_shadow_ray_cpu(p.gs(), rays[i]);
            bool brute = false;
            for (std::size_t t = 0; t < gs.scene.triangles.size() && !brute; ++t)
                brute = gs.scene.caster[t] && intersect_watertight(gs.scene.triangles[t], rays[i].origin, rays[i].dir, 0.0f, rays[i].t_max);
            wrong += want[i] != (mirror ? 1 : 0) || mirror != brute;
        }
        EXPECT_EQ(wrong, 0u) << mesh;
        SegmentTracer broken(p.gs(), limits(0), {.shader_dir = dir, .prepass = Prepass::never});
        const std::vector<uint8_t> got = broken.trace(rays);
        std::size_t differ = 0;
        for (std::size_t i = 0; i < rays.size(); ++i) differ += got[i] != want[i];
        std::cout << "[ broken   ] every cluster box one ulp smaller, " << std::filesystem::path(mesh).filename().string() << ": "
                  << differ << " of " << rays.size() << " answers differ from the mirror's\n";
        caught += differ;
    }
    EXPECT_GT(caught, 0u);
}

// A driver that caps loops, a grid whose walks reach the cap, and a context without GL 4.5 (no
// way to resume): refused with one clear line naming the cap and the version, never holes.
TEST(ResumeRefusal, RefusesWhereCutWalksCannotBeResumed) {
    EXPECT_EQ(resume_refusal(0, 65535, 33), "");
    EXPECT_EQ(resume_refusal(4, 65535, 45), "");
    const std::string why = resume_refusal(4, 65535, 43);
    EXPECT_NE(why.find("65535 iterations"), std::string::npos) << why;
    EXPECT_NE(why.find("context is 4.3"), std::string::npos) << why;
    EXPECT_EQ(why.find('\n'), std::string::npos) << why;
}

// Exact on a driver whose division is not correctly rounded (docs/design.md §2 C6): with every
// division and reciprocal of the walk and the watertight test moved by 3 ulps (the model patch
// tests/broken/inexact_division.glsl; up, down, scattered), the GPU's walk over two-level and
// uniform grids answers 20,000 stress segments exactly as the GPU's brute force with the same
// arithmetic does; the same model over grids built without margins is caught at 1 ulp.
TEST_F(Render, GpuWalkCoversUnderDivisionError) {
    const PreparedScene p = prepared(kTeapot, Method::twolevel, 8u);
    auto grid = [&](BuildOptions opt) {
        BuildReport report;
        return GridScene{p.gs().scene, build_grid(p.gs().scene, opt, report), {}};
    };
    BuildOptions two8, uni;
    two8.budget = 8;
    uni.uniform_resolution = 20;
    const GridScene brute{p.gs().scene, single_cell_grid(p.gs().scene)};
    const auto rays = test::stress_segments(p.gs(), 20000, 23);
    auto differ = [&](const GridScene& gs, int ulps, int mode) {
        const std::string dir = test::shader_dir_with_patches(kBroken + "inexact_division.glsl",
                                                              fmt::format("segments_division_{}_{}", ulps, mode),
                                                              {{"@ULPS@", std::to_string(ulps)}, {"@MODE@", std::to_string(mode)}});
        SegmentTracer walk(gs, query_texture_limits(), {.shader_dir = dir});
        SegmentTracer all(brute, query_texture_limits(), {.shader_dir = dir});
        const std::vector<uint8_t> a = walk.trace(rays), b = all.trace(rays);
        std::size_t n = 0;
        for (std::size_t i = 0; i < rays.size(); ++i) n += a[i] != b[i];
        return n;
    };
    for (int mode : {0, 1, 2}) {
        EXPECT_EQ(differ(grid(two8), 3, mode), 0u) << "two-level, mode " << mode;
        EXPECT_EQ(differ(grid(uni), 3, mode), 0u) << "uniform, mode " << mode;
    }
    // The work, though, moves with the rounding: why GPU = mirror compares only answers on a
    // driver whose arithmetic is not IEEE (counter_mismatches).
    {
        const std::string dir = test::shader_dir_with_patches(kBroken + "inexact_division.glsl", "segments_division_counters",
                                                              {{"@ULPS@", "3"}, {"@MODE@", "2"}});
        const GridScene gs = grid(two8);
        SegmentTracer walk(gs, query_texture_limits(), {.shader_dir = dir, .counters = true});
        (void)walk.trace(rays);
        std::size_t moved = 0;
        for (std::size_t i = 0; i < rays.size(); ++i) {
            TraceCounters c;
            (void)trace_shadow_ray_cpu(gs, rays[i], {}, &c);
            moved += walk.last_counters()[i] !=
                     glm::uvec2(static_cast<uint32_t>(c.coarse_steps + c.fine_steps), static_cast<uint32_t>(c.triangle_tests));
        }
        std::cout << "[ division ] 3 ulps scattered: " << moved << " of " << rays.size()
                  << " segments' cells or tests differ from the mirror's, every answer as brute force's\n";
        EXPECT_GT(moved, 0u);
    }
    two8.margin_scale = uni.margin_scale = 0.0f;
    std::size_t caught = 0;
    for (int mode : {0, 1, 2}) caught += differ(grid(two8), 1, mode) + differ(grid(uni), 1, mode);
    std::cout << "[ broken   ] grids without margins at 1 ulp: " << caught << " of " << 6 * rays.size()
              << " answers differ from brute force\n";
    EXPECT_GT(caught, 0u);
}

// The segment passes' timing floor (walk off) answers every segment unblocked, with and without
// the pre-pass, where the real passes block many: a floor that still walked would not.
TEST_F(Render, SegmentPassesWithoutTheWalkAnswerUnblocked) {
    const PreparedScene p = prepared(kTeapot, Method::twolevel, 32u);
    const auto rays = test::stress_segments(p.gs(), 4000, 31);
    for (const Prepass pre : {Prepass::always, Prepass::never}) {
        SegmentTracerOptions o;
        o.prepass = pre;
        SegmentTracer gpu(p.gs(), query_texture_limits(), o);
        o.walk = false;
        SegmentTracer floor(p.gs(), query_texture_limits(), o);
        EXPECT_GT(count(gpu.trace(rays), 1), rays.size() / 20);
        EXPECT_EQ(count(floor.trace(rays), 0), rays.size());
    }
}

// The pre-pass may leave out only segments the walk would not enter: one that also drops the
// segments crossing the grid box from outside must be caught by the mirror comparison.
TEST_F(Render, PrepassThatDropsSegmentsFromOutsideIsCaught) {
    const PreparedScene p = prepared(kTeapot, Method::twolevel, 32u);
    ASSERT_TRUE(geometry_beyond_grid(p.gs()));  // the ground reaches beyond the casters' box
    const auto rays = test::stress_segments(p.gs(), 20000, 29);
    const std::string broken = test::shader_dir_with_patch(
        "traverse.glsl", std::string(GRIDSHADOW_SOURCE_DIR) + "/tests/broken/traverse_prepass_origin_only.glsl",
        "prepass_origin_only_segments");
    SegmentTracer gpu(p.gs(), query_texture_limits(), {.shader_dir = broken});
    ASSERT_TRUE(gpu.uses_prepass());
    const std::vector<uint8_t> got = gpu.trace(rays);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) differ += got[i] != (trace_shadow_ray_cpu(p.gs(), rays[i]) ? 1 : 0);
    std::cout << "[ broken   ] pre-pass keeps only segments starting in the box: " << differ << " of "
              << rays.size() << " answers differ\n";
    EXPECT_GT(differ, rays.size() / 100);
}

// Segments that graze the focus box where it is tightest: through points within 2 delta of each
// caster vertex that sets one of the box's faces, outside and inside it, along the face and
// slightly across it. A box a little too small (or a clip that rounds the wrong way) answers
// some of them without the walk the teapot's triangles there need.
std::vector<ShadowRay> focus_grazing_segments(const GridScene& gs, const FocusBox& f) {
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    std::vector<glm::vec3> vertices;
    for (uint32_t i = 0; i < gs.scene.triangles.size(); ++i) {
        if (!gs.scene.caster[i] || std::find(f.big.begin(), f.big.end(), i) != f.big.end()) continue;
        for (const glm::vec3& v : gs.scene.triangles[i]) {
            vertices.push_back(v);
            lo = glm::min(lo, v);
            hi = glm::max(hi, v);
        }
    }
    const float delta = gs.grid.delta, length = 0.2f * glm::length(hi - lo);
    std::mt19937 rng(47);
    std::uniform_real_distribution<float> angle(0.0f, 6.2831853f);
    std::vector<ShadowRay> out;
    for (int a = 0; a < 3; ++a) {
        for (int side = 0; side < 2; ++side) {
            const float bound = side == 0 ? lo[a] : hi[a], inward = side == 0 ? 1.0f : -1.0f;
            int used = 0;
            for (const glm::vec3& v : vertices) {
                if (v[a] != bound || used == 8) continue;
                ++used;
                for (float e : {-2.0f, -1.0f, -0.5f, 0.0f, 0.5f, 1.0f, 2.0f}) {
                    glm::vec3 p = v;
                    p[a] += inward * e * delta;
                    for (int k = 0; k < 4; ++k) {
                        const float phi = angle(rng);
                        glm::vec3 u(0.0f);
                        u[(a + 1) % 3] = std::cos(phi);
                        u[(a + 2) % 3] = std::sin(phi);
                        for (float tilt : {0.0f, 1e-4f, -1e-4f}) {
                            ShadowRay r;
                            r.origin = p + length * u;
                            glm::vec3 end = p - length * u;
                            end[a] += tilt * length;
                            r.dir = end - r.origin;
                            out.push_back(r);
                        }
                    }
                }
            }
        }
    }
    return out;
}

// The camera of the roof scene's frames: under the roof, towards the teapot.
void under_roof(RenderSettings& s) {
    s.camera.eye = glm::vec3(14.0f, -16.0f, 3.5f);
    s.camera.target = glm::vec3(-3.0f, 1.0f, 0.0f);
}

// The pre-pass of a scene with a focus box (focus_box.hpp: the roof and the ground of
// tests/scenes/roof_stadium.json are big, the teapot is the rest) answers the segments that miss
// the teapot's box by testing the four big casters alone: the same answers as the walk, with the
// pre-pass and without it, on segments many of which only the roof blocks and on segments that
// graze the box; and the same work as the CPU mirror that models the pre-pass, segment by segment.
TEST_F(Render, FocusPrepassAnswersAsTheWalkWould) {
    const PreparedScene p = prepared(kRoofStadium, Method::twolevel, 32u);
    const std::optional<FocusBox> focus = find_focus_box(p.gs());
    ASSERT_TRUE(focus);
    ASSERT_EQ(focus->big.size(), 4u);
    ASSERT_FALSE(geometry_beyond_grid(p.gs()));  // without the focus box no pre-pass would run
    auto rays = test::stress_segments(p.gs(), 20000, 41);
    const auto grazing = focus_grazing_segments(p.gs(), *focus);
    ASSERT_GT(grazing.size(), 3000u);
    rays.insert(rays.end(), grazing.begin(), grazing.end());
    TraceSwitches with_focus;
    with_focus.focus = &*focus;
    std::size_t outside_blocked = 0;  // stress segments the pre-pass answers blocked
    for (std::size_t i = 0; i < rays.size(); ++i) {
        TraceCounters c;
        const bool blocked = trace_shadow_ray_cpu(p.gs(), rays[i], with_focus, &c);
        EXPECT_EQ(blocked, trace_shadow_ray_cpu(p.gs(), rays[i])) << "segment " << i;
        outside_blocked += i < 20000 && c.coarse_steps == 0 && blocked;
    }
    EXPECT_GT(outside_blocked, 1000u);
    for (const Prepass pre : {Prepass::automatic, Prepass::never}) {
        SCOPED_TRACE(pre == Prepass::automatic ? "pre-pass" : "one pass");
        SegmentTracer gpu(p.gs(), query_texture_limits(), {.prepass = pre});
        EXPECT_EQ(gpu.uses_prepass(), pre == Prepass::automatic);
        const std::vector<uint8_t> got = gpu.trace(rays);
        std::size_t differ = 0;
        for (std::size_t i = 0; i < rays.size(); ++i)
            if (got[i] != (trace_shadow_ray_cpu(p.gs(), rays[i]) ? 1 : 0) && differ++ < 5)
                ADD_FAILURE() << "segment " << i << ": gpu " << int(got[i]);
        EXPECT_EQ(differ, 0u);
    }
    SegmentTracer counting(p.gs(), query_texture_limits(), {.counters = true});
    (void)counting.trace(rays);
    std::size_t work_differs = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        TraceCounters c;
        (void)trace_shadow_ray_cpu(p.gs(), rays[i], with_focus, &c);
        work_differs += counting.last_counters()[i] !=
                        glm::uvec2(static_cast<uint32_t>(c.coarse_steps + c.fine_steps), static_cast<uint32_t>(c.triangle_tests));
    }
    EXPECT_EQ(work_differs, 0u);
    // The frame, seen from under the roof: the teapot, its shadow and the roof's on the ground,
    // the same with the focus pre-pass and without it.
    const Light light{false, glm::vec3(30.0f, 20.0f, 40.0f)};
    const FrameImages with = render(p, Method::twolevel, 128, 0, light, false, under_roof);
    const FrameImages without = render(p, Method::twolevel, 128, 0, light, false, +[](RenderSettings& s) {
        under_roof(s);
        s.walk.focus = false;
    });
    EXPECT_EQ(with.shadow, without.shadow);
    EXPECT_GT(count(with.shadow, 1), with.shadow.size() / 20);
    EXPECT_GT(count(with.shadow, 0), with.shadow.size() / 5);
}

// Broken pre-passes are caught by the mirror: one that answers the segments outside the focus box
// without testing the big casters (nothing but ground out there, it assumes), one whose box is a
// delta smaller than its casters' bounds, and one whose box is exactly their bounds (no margin:
// the float clip rounds a few grazing segments out).
TEST_F(Render, FocusPrepassThatIgnoresTheBigCastersOrShrinksTheBoxIsCaught) {
    const PreparedScene p = prepared(kRoofStadium, Method::twolevel, 32u);
    const std::optional<FocusBox> focus = find_focus_box(p.gs());
    ASSERT_TRUE(focus);
    auto rays = test::stress_segments(p.gs(), 20000, 43);
    const std::size_t stress = rays.size();
    const auto grazing = focus_grazing_segments(p.gs(), *focus);
    rays.insert(rays.end(), grazing.begin(), grazing.end());
    std::vector<uint8_t> want(rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i) want[i] = trace_shadow_ray_cpu(p.gs(), rays[i]) ? 1 : 0;
    struct Broken {
        const char* patch;
        const char* what;
        bool among_stress;  // caught among the stress segments; else among the grazing ones
        std::size_t more_than;
    };
    for (const Broken& b : {Broken{"traverse_focus_ignores_big.glsl", "ignores the big casters", true, 1000},
                            Broken{"traverse_focus_box_too_small.glsl", "box a delta too small", false, 100},
                            Broken{"traverse_focus_box_no_margin.glsl", "box without its margin", false, 0}}) {
        const std::string broken = test::shader_dir_with_patch(
            "traverse.glsl", std::string(GRIDSHADOW_SOURCE_DIR) + "/tests/broken/" + b.patch, b.patch);
        SegmentTracer gpu(p.gs(), query_texture_limits(), {.shader_dir = broken});
        ASSERT_TRUE(gpu.uses_prepass());
        const std::vector<uint8_t> got = gpu.trace(rays);
        std::size_t differ_stress = 0, differ_grazing = 0;
        for (std::size_t i = 0; i < rays.size(); ++i) (i < stress ? differ_stress : differ_grazing) += got[i] != want[i];
        std::cout << "[ broken   ] focus pre-pass, " << b.what << ": " << differ_stress << " of " << stress
                  << " stress and " << differ_grazing << " of " << rays.size() - stress << " grazing answers differ\n";
        EXPECT_GT(b.among_stress ? differ_stress : differ_grazing, b.more_than);
    }
}

// The same cells and triangles, not only the same answers: the shader's loops are arranged for
// llvmpipe's SIMD execution, the CPU mirror's are nested, and both must do the same work. That
// holds bit for bit only where the driver's arithmetic is IEEE, as the mirror's is; on another
// driver the cells a segment visits move with its division's rounding, and the segments' answers
// are compared instead (TextureLimits::ieee_arithmetic).
std::size_t counter_mismatches(const PreparedScene& p, const std::vector<ShadowRay>& rays,
                               const std::optional<std::filesystem::path>& shader_dir, int emulate_loop_cap = 0) {
    const TextureLimits limits = query_texture_limits();
    SegmentTracer gpu(p.gs(), limits, {.shader_dir = shader_dir, .counters = true, .emulate_loop_cap = emulate_loop_cap});
    const std::vector<uint8_t> answers = gpu.trace(rays);
    const auto& got = gpu.last_counters();
    EXPECT_EQ(got.size(), rays.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < rays.size() && i < got.size(); ++i) {
        TraceCounters c;
        const bool blocked = trace_shadow_ray_cpu(p.gs(), rays[i], gpu.walk().switches(), &c);  // the same variant
        const glm::uvec2 want(static_cast<uint32_t>(c.coarse_steps + c.fine_steps), static_cast<uint32_t>(c.triangle_tests));
        differ += limits.ieee_arithmetic ? got[i] != want : answers[i] != (blocked ? 1 : 0);
    }
    return differ;
}

// Broken variants that change only the work, not the answers, show only where the work is
// compared.
bool work_is_compared() {
    static const bool ieee = [] {
        const bool v = query_texture_limits().ieee_arithmetic;
        if (!v) std::cout << "[ driver   ] arithmetic not IEEE: GPU = mirror compares answers, not counters\n";
        return v;
    }();
    return ieee;
}

// The bench's lane-utilization figure: each segment's group value is the most of its group of
// kSimdGroup consecutive segments (the last group short), and it is not just the segment's own.
std::size_t group_mismatches(const std::vector<glm::uvec2>& own, const std::vector<glm::uvec2>& group, std::size_t size) {
    std::size_t differ = 0;
    for (std::size_t i = 0; i < own.size(); ++i) {
        glm::uvec2 m(0);
        for (std::size_t j = i / size * size; j < std::min(own.size(), i / size * size + size); ++j) m = glm::max(m, own[j]);
        differ += group[i] != m;
    }
    return differ;
}

// The walk's variant is one value: each GS_ variant define written once (no #undef anywhere), the
// request's ablations in both the defines and the CPU mirror's switches, the grid's own variant
// kept or given up as asked.
TEST_F(Render, WalkVariantIsDecidedOnce) {
    const PreparedScene brute = prepared(kTeapot, Method::brute);
    const PackedScene packed = pack_scene(brute.gs(), query_texture_limits());
    ASSERT_TRUE(packed.variant.single_cell);
    EXPECT_EQ(packed.defines.find("GS_SINGLE_CELL"), std::string::npos) << "the packer decides no variant";
    WalkRequest plain, general;
    general.specialize = false;
    general.clip_to_grid = false;
    general.jump_empty_space = false;
    const WalkVariant a = decide_walk(packed, brute.gs().grid, plain), b = decide_walk(packed, brute.gs().grid, general);
    EXPECT_TRUE(a.single_cell);
    EXPECT_FALSE(b.single_cell);
    EXPECT_TRUE(b.has_fine);
    for (const WalkVariant* v : {&a, &b}) {
        const std::string d = v->defines();
        EXPECT_EQ(d.find("#undef"), std::string::npos);
        for (const char* name : {"GS_SINGLE_CELL ", "GS_HAS_FINE ", "GS_SKIP_EMPTY_COARSE ", "GS_JUMP_EMPTY ", "GS_CLIP ",
                                 "GS_SKIP_EMPTY ", "GS_FOCUS_BIG ", "GS_RESUMABLE "}) {
            const std::size_t at = d.find(std::string("#define ") + name);
            EXPECT_NE(at, std::string::npos) << name;
            EXPECT_EQ(d.find(std::string("#define ") + name, at + 1), std::string::npos) << name << " twice";
        }
    }
    EXPECT_NE(b.defines().find("#define GS_CLIP 0\n"), std::string::npos);
    EXPECT_FALSE(b.switches().clip_to_grid);
    EXPECT_FALSE(b.switches().jump_empty);
    EXPECT_TRUE(a.switches().clip_to_grid);
}

TEST_F(Render, GroupCountersAreTheMostOfEachSimdGroup) {
    const PreparedScene p = prepared(kTeapot, Method::twolevel, 32u);
    const auto rays = test::stress_segments(p.gs(), 2003, 37);  // 250 groups and a short one
    SegmentTracer gpu(p.gs(), query_texture_limits(), {.counters = true});
    (void)gpu.trace(rays);
    const std::vector<glm::uvec2> group = gpu.last_group_counters();
    ASSERT_EQ(group.size(), rays.size());
    EXPECT_EQ(group_mismatches(gpu.last_counters(), group, SegmentTracer::kSimdGroup), 0u);
    std::size_t waiting = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) waiting += group[i] != gpu.last_counters()[i];
    EXPECT_GT(waiting, rays.size() / 10);
    // Groups of 16 (a whole 4x4 block) are not what the figure says: the check sees the difference.
    std::vector<glm::uvec2> block(rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i)
        for (std::size_t j = i / 16 * 16; j < std::min(rays.size(), i / 16 * 16 + 16); ++j)
            block[i] = glm::max(block[i], gpu.last_counters()[j]);
    const std::size_t broken = group_mismatches(gpu.last_counters(), block, SegmentTracer::kSimdGroup);
    std::cout << "[ broken   ] groups of 16: " << broken << " of " << rays.size() << " group values wrong\n";
    EXPECT_GT(broken, rays.size() / 20);
}

TEST_F(Render, GpuCountersEqualCpuMirror) {
    for (const auto& [method, budget] : {std::pair{Method::twolevel, 8u}, std::pair{Method::twolevel, 32u},
                                         std::pair{Method::uniform, 0u}, std::pair{Method::brute, 0u}}) {
        SCOPED_TRACE(::testing::Message() << method_name(method) << " budget " << budget);
        const PreparedScene p = prepared(kTeapot, method, budget ? std::optional<uint32_t>(budget) : std::nullopt);
        const auto rays = test::stress_segments(p.gs(), method == Method::brute ? 2000 : 20000, 23);
        EXPECT_EQ(counter_mismatches(p, rays, std::nullopt), 0u);
    }
    // A coarse grid mostly empty (dense coarse cells around the teapot) with sub-grids: the
    // variant that passes empty coarse cells in a loop of their own does the same work and
    // gives the same answers.
    {
        GridRequest r;
        r.method = Method::twolevel;
        r.budget = 8u;
        r.build.coarse_density = 1.0;
        const PreparedScene dense = prepare_scene(kTeapot, r);
        const PackedScene packed = pack_scene(dense.gs(), query_texture_limits());
        ASSERT_TRUE(packed.variant.has_fine);
        ASSERT_TRUE(packed.variant.skip_empty_coarse);
        const auto rays = test::stress_segments(dense.gs(), 20000, 31);
        EXPECT_EQ(counter_mismatches(dense, rays, std::nullopt), 0u);
        SegmentTracer gpu(dense.gs(), query_texture_limits());
        const std::vector<uint8_t> got = gpu.trace(rays);
        std::size_t differ = 0;
        for (std::size_t i = 0; i < rays.size(); ++i) differ += got[i] != (trace_shadow_ray_cpu(dense.gs(), rays[i]) ? 1 : 0);
        EXPECT_EQ(differ, 0u);
        // The loop's own walk is checked too: one that runs past the segment must be caught.
        const std::string past = test::shader_dir_with_patch(
            "traverse.glsl", std::string(GRIDSHADOW_SOURCE_DIR) + "/tests/broken/traverse_coarse_skip_past_segment.glsl",
            "coarse_skip_past_segment");
        const std::size_t broken = counter_mismatches(dense, rays, past);
        std::cout << "[ broken   ] coarse skip loop past the segment: " << broken << " of " << rays.size()
                  << " segments' counters differ\n";
        if (work_is_compared()) {
            EXPECT_GT(broken, rays.size() / 100);
        }
    }
    // A fine walk that runs past the segment gives the same answers and must still be caught.
    const PreparedScene p = prepared(kTeapot, Method::twolevel, 8u);
    const auto rays = test::stress_segments(p.gs(), 20000, 23);
    const std::string broken = test::shader_dir_with_patch(
        "traverse.glsl", std::string(GRIDSHADOW_SOURCE_DIR) + "/tests/broken/traverse_fine_walk_past_segment.glsl",
        "fine_walk_past_segment");
    const std::size_t differ = counter_mismatches(p, rays, broken);
    std::cout << "[ broken   ] fine walk past the segment: " << differ << " of " << rays.size() << " segments' counters differ\n";
    if (work_is_compared()) {
        EXPECT_GT(differ, rays.size() / 100);
    }
}

// Jumps through empty space (forced on, where the rule would leave them off): the GPU does the
// same work as the CPU mirror and gives its answers, visits fewer cells than stepping, and a
// jump one cell too long is caught by the answers.
TEST_F(Render, EmptySpaceJumpsMatchTheCpuMirror) {
    const std::string too_far = test::shader_dir_with_patch(
        "traverse.glsl", kBroken + "traverse_jump_one_too_far.glsl", "jump_one_too_far_segments");
    GridRequest dense;
    dense.method = Method::twolevel;
    dense.budget = 8u;
    dense.build.coarse_density = 1.0;  // mostly empty coarse cells: the coarse loop jumps too
    for (const auto& [name, scene] : {std::pair{"teapot 8", prepared(kTeapot, Method::twolevel, 8u)},
                                      std::pair{"teapot 8, dense coarse", prepare_scene(kTeapot, dense)},
                                      std::pair{"uniform 20", prepared(kTeapot, Method::uniform)}}) {
        SCOPED_TRACE(name);
        GridScene jumping = scene.gs(), stepping_only = scene.gs();
        jumping.grid.empty_reach = compute_empty_reach(jumping.grid);
        stepping_only.grid.empty_reach.clear();
        const PreparedScene p{ShadowGrid(std::make_shared<const GridScene>(std::move(jumping)))};
        const PreparedScene stepping{ShadowGrid(std::make_shared<const GridScene>(std::move(stepping_only)))};
        ASSERT_TRUE(pack_scene(p.gs(), query_texture_limits()).variant.jump_empty);
        const auto rays = test::stress_segments(p.gs(), 20000, 37);
        EXPECT_EQ(counter_mismatches(p, rays, std::nullopt), 0u);
        SegmentTracer gpu(p.gs(), query_texture_limits(), {.counters = true});
        const std::vector<uint8_t> got = gpu.trace(rays);
        SegmentTracer steps(stepping.gs(), query_texture_limits(), {.counters = true});
        const std::vector<uint8_t> stepped = steps.trace(rays);
        std::size_t differ = 0, cells = 0, cells_stepping = 0;
        for (std::size_t i = 0; i < rays.size(); ++i) {
            differ += got[i] != (trace_shadow_ray_cpu(p.gs(), rays[i]) ? 1 : 0) || got[i] != stepped[i];
            cells += gpu.last_counters()[i].x;
            cells_stepping += steps.last_counters()[i].x;
        }
        EXPECT_EQ(differ, 0u);
        std::cout << "[ jumps    ] " << name << ": " << cells << " cells visited against " << cells_stepping
                  << " stepping\n";
        EXPECT_LT(cells, cells_stepping * 9 / 10);
        SegmentTracer broken(p.gs(), query_texture_limits(), {.shader_dir = too_far});
        const std::vector<uint8_t> wrong = broken.trace(rays);
        std::size_t missed = 0;
        for (std::size_t i = 0; i < rays.size(); ++i) missed += wrong[i] != got[i];
        std::cout << "[ broken   ] " << name << ", jumps one cell too far: " << missed << " of " << rays.size()
                  << " answers differ\n";
        EXPECT_GT(missed, 10u);
    }
}

// Walks cut by a loop cap (loop_cap.hpp) and continued by resume passes give the CPU mirror's
// answers and do its work exactly, counted across the passes: under an emulated per-pixel cap of
// a few iterations every loop of the walk is cut somewhere (each cut site of traverse.glsl), on
// grids with and without sub-grids, with empty coarse cells in their own loop, and on one cell.
TEST_F(Render, CutWalksResumeExactly) {
    const std::string skips = test::shader_dir_with_patch(
        "traverse.glsl", kBroken + "traverse_resume_skips_a_reference.glsl", "resume_skips_a_reference");
    const std::string unnoticed = test::shader_dir_with_patch(
        "traverse.glsl", kBroken + "traverse_cut_unnoticed.glsl", "cut_unnoticed");
    GridRequest dense;
    dense.method = Method::twolevel;
    dense.budget = 8u;
    dense.build.coarse_density = 1.0;
    for (const auto& [name, scene] : {std::pair{"teapot 8", prepared(kTeapot, Method::twolevel, 8u)},
                                      std::pair{"teapot 8, dense coarse", prepare_scene(kTeapot, dense)},
                                      std::pair{"uniform 20", prepared(kTeapot, Method::uniform)},
                                      std::pair{"brute", prepared(kTeapot, Method::brute)}}) {
        const PreparedScene& p = scene;
        const bool brute = std::string(name) == "brute";
        const auto rays = test::stress_segments(p.gs(), brute ? 2000 : 8000, 41);
        std::vector<uint8_t> want(rays.size());
        for (std::size_t i = 0; i < rays.size(); ++i) want[i] = trace_shadow_ray_cpu(p.gs(), rays[i]) ? 1 : 0;
        for (int cap : brute ? std::vector<int>{97, 1000} : std::vector<int>{2, 5, 23}) {
            SCOPED_TRACE(::testing::Message() << name << ", cap " << cap);
            EXPECT_EQ(counter_mismatches(p, rays, std::nullopt, cap), 0u);
            SegmentTracer gpu(p.gs(), query_texture_limits(), {.emulate_loop_cap = cap});
            const std::vector<uint8_t> got = gpu.trace(rays);
            std::size_t differ = 0;
            for (std::size_t i = 0; i < rays.size(); ++i) differ += got[i] != want[i];
            EXPECT_EQ(differ, 0u);
            std::cout << "[ resumed  ] " << name << ", cap " << cap << ": " << gpu.last_resume_passes()
                      << " resume passes, " << differ << " of " << rays.size() << " answers differ\n";
            EXPECT_GE(gpu.last_resume_passes(), 3);  // walks were cut, more than once
            EXPECT_LT(gpu.last_resume_passes(), gpu.max_resume_passes());
            if (cap != (brute ? 97 : 2)) continue;  // the broken variants at the tightest cap
            for (const auto& [what, dir] : {std::pair{"resume skips a reference", skips},
                                            std::pair{"cut unnoticed", unnoticed}}) {
                SegmentTracer broken(p.gs(), query_texture_limits(), {.shader_dir = dir, .emulate_loop_cap = cap});
                const std::vector<uint8_t> wrong = broken.trace(rays);
                std::size_t missed = 0;
                for (std::size_t i = 0; i < rays.size(); ++i) missed += wrong[i] != want[i];
                std::cout << "[ broken   ] " << name << ", cap " << cap << ", " << what << ": " << missed
                          << " answers differ\n";
                EXPECT_GT(missed, 0u) << what;
            }
        }
    }
    // A frame: the same shadow as without a cap, and the same work per pixel counted across the
    // passes (cost.npy).
    const PreparedScene p = prepared(kTeapot, Method::twolevel, 8u);
    const FrameImages ref = render(p, Method::twolevel, 96, 0, {}, false, +[](RenderSettings& s) { s.walk.counters = true; });
    RenderSettings rs;
    rs.width = rs.height = 96;
    rs.camera = frame_camera(p.grid.caster_bounds(), 1.0f);
    rs.light = default_light(p.grid.caster_bounds());
    rs.walk.emulate_loop_cap = 5;
    rs.walk.counters = true;
    ShadowRenderer capped(p.gs(), query_texture_limits(), rs);
    (void)capped.render();
    EXPECT_GE(capped.last_resume_passes(), 3);
    const FrameImages got = capped.read_back(false);
    EXPECT_EQ(got.shadow, ref.shadow);
    EXPECT_EQ(got.cost, ref.cost);
}

// The real cap's proof on `gs`, whose walks for `rays` (all blocked) reach llvmpipe's cap: the
// resumed walks find every blocker; without resume passes, or with the cut left unnoticed
// (tests/broken/traverse_cut_unnoticed.glsl), every segment comes back clear. Returns the passes.
int expect_real_cap_resumed(const GridScene& gs, const std::vector<ShadowRay>& rays, const std::string& tag) {
    const TextureLimits limits = query_texture_limits();
    EXPECT_GT(pack_scene(gs, limits).variant.resume_passes, 0);
    SegmentTracer gpu(gs, limits);
    EXPECT_EQ(count(gpu.trace(rays), 1), rays.size());
    EXPECT_GE(gpu.last_resume_passes(), 1);
    TextureLimits uncapped = limits;
    uncapped.loop_cap = 0;
    SegmentTracer plain(gs, uncapped);
    EXPECT_EQ(count(plain.trace(rays), 0), rays.size()) << "the cap no longer cuts this walk: the test proves nothing";
    SegmentTracer broken(gs, limits, {.shader_dir = test::shader_dir_with_patch("traverse.glsl", kBroken + "traverse_cut_unnoticed.glsl", tag)});
    EXPECT_EQ(count(broken.trace(rays), 0), rays.size());
    return gpu.last_resume_passes();
}

// llvmpipe's own cap: one cell of 70,000 triangles that do not block, then one that does. Every
// segment's walk reaches the blocker only after the cap; without resume passes (a context
// without a known cap) all of them come back unblocked, with them all blocked.
TEST_F(Render, LlvmpipeLoopCapIsResumed) {
    const TextureLimits limits = query_texture_limits();
    if (limits.loop_cap == 0) GTEST_SKIP() << "this driver caps no loops";
    GridScene gs;
    const int n = 70000;
    for (int i = 0; i < n; ++i) {
        const float x = 4.0f + 1e-4f * static_cast<float>(i);
        gs.scene.triangles.push_back({glm::vec3(x, 0, 0), glm::vec3(x + 1e-4f, 0, 0), glm::vec3(x, 1e-4f, 0)});
    }
    gs.scene.triangles.push_back({glm::vec3(-1, -1, 0.5f), glm::vec3(2, -1, 0.5f), glm::vec3(-1, 2, 0.5f)});
    gs.scene.caster.assign(gs.scene.triangles.size(), 1);
    gs.grid = single_cell_grid(gs.scene);
    std::vector<ShadowRay> rays;
    for (int i = 0; i < 64; ++i)
        rays.push_back({glm::vec3(0.01f * static_cast<float>(i % 8), 0.01f * static_cast<float>(i / 8), 0.0f),
                        glm::vec3(0, 0, 1), 1.0f, -1});
    for (const ShadowRay& r : rays) ASSERT_TRUE(trace_shadow_ray_cpu(gs, r));
    const int passes = expect_real_cap_resumed(gs, rays, "cut_unnoticed_real_cap");
    std::cout << "[ cap      ] " << n + 1 << " triangles in one cell: " << passes
              << " resume passes; without them every segment is a hole\n";
}

// llvmpipe's own cap on walks of many cells: a column of four cells, each listing 20,000
// triangles the segments pass beside, the last list ending with a blocker, so only the sum over
// the cells reaches the cap (no single list does) and the cut falls in the last cell's list:
// coarse cells, and the fine cells of one coarse cell's sub-grid. The casters are all small, so
// no focus box answers the segments before the walk. Without resume passes every segment is a
// hole; with them every one is blocked, as on the CPU.
TEST_F(Render, LlvmpipeLoopCapIsResumedAcrossCells) {
    const TextureLimits limits = query_texture_limits();
    if (limits.loop_cap == 0) GTEST_SKIP() << "this driver caps no loops";
    constexpr int kCells = 4, kPerCell = 20000;
    static_assert(kPerCell < kGallivmLoopCap && (kCells - 1) * kPerCell < kGallivmLoopCap &&
                  kCells * kPerCell > kGallivmLoopCap);
    for (const bool subgrid : {false, true}) {
        SCOPED_TRACE(subgrid ? "fine cells of a sub-grid" : "coarse cells");
        GridScene gs;
        std::vector<CellRecord> column;
        for (int c = 0; c < kCells; ++c) {
            const float z = -1.0f + (static_cast<float>(c) + 0.5f) * 2.0f / kCells;
            column.push_back({static_cast<uint32_t>(gs.grid.references.size()), uint32_t{kPerCell} + (c + 1 == kCells)});
            for (int i = 0; i < kPerCell; ++i) {  // beside the segments, inside the cell
                const float x = 0.5f + 2e-5f * static_cast<float>(i);
                gs.grid.references.push_back(static_cast<uint32_t>(gs.scene.triangles.size()));
                gs.scene.triangles.push_back({glm::vec3(x, 0.5f, z), glm::vec3(x + 1e-5f, 0.5f, z), glm::vec3(x, 0.5f + 1e-5f, z)});
            }
        }
        gs.grid.references.push_back(static_cast<uint32_t>(gs.scene.triangles.size()));
        const float z_block = 1.0f - 1.0f / kCells;
        gs.scene.triangles.push_back(
            {glm::vec3(-0.2f, -0.2f, z_block), glm::vec3(0.4f, -0.2f, z_block), glm::vec3(-0.2f, 0.4f, z_block)});
        gs.scene.caster.assign(gs.scene.triangles.size(), 1);
        gs.grid.coarse.origin = glm::vec3(-1.0f);
        if (!subgrid) {
            gs.grid.coarse.cell_size = glm::vec3(2.0f, 2.0f, 2.0f / kCells);
            gs.grid.coarse.resolution = glm::ivec3(1, 1, kCells);
            gs.grid.cells = column;
        } else {
            gs.grid.coarse.cell_size = glm::vec3(2.0f);
            gs.grid.coarse.resolution = glm::ivec3(1);
            gs.grid.cells.push_back({0, kSubgridFlag});
            SubgridRecord sg{};
            sg.origin = glm::vec3(-1.0f);
            sg.cell_size = glm::vec3(2.0f, 2.0f, 2.0f / kCells);
            sg.resolution_packed = pack_subgrid_resolution(glm::ivec3(1, 1, kCells));
            sg.cells_begin = 1;
            gs.grid.subgrids.push_back(sg);
            gs.grid.cells.insert(gs.grid.cells.end(), column.begin(), column.end());
        }
        std::vector<ShadowRay> rays;
        for (int i = 0; i < 64; ++i)
            rays.push_back({glm::vec3(0.01f * static_cast<float>(i % 8), 0.01f * static_cast<float>(i / 8), -0.99f),
                            glm::vec3(0, 0, 1.98f), 1.0f, -1});
        for (const ShadowRay& r : rays) {
            TraceCounters k;
            ASSERT_TRUE(trace_shadow_ray_cpu(gs, r, {}, &k));
            ASSERT_EQ(k.triangle_tests, kCells * kPerCell + 1);  // every list on the way, whole
        }
        ASSERT_FALSE(find_focus_box(gs).has_value());
        const int passes = expect_real_cap_resumed(gs, rays, "cut_unnoticed_cells");
        std::cout << "[ cap      ] " << kCells << (subgrid ? " fine" : " coarse") << " cells of " << kPerCell
                  << ", the blocker last: " << passes << " resume passes; without them every segment is a hole\n";
    }
}

TEST_F(Render, ExactMethodsAndTextureLimitsAgreePixelForPixel) {
    for (const std::string& input : {kTeapot, kFiveCubes}) {
        for (std::optional<Light> light : {std::optional<Light>{}, std::optional<Light>{Light{true, glm::vec3(-0.4f, 0.7f, 1.0f)}}}) {
            SCOPED_TRACE(::testing::Message() << input << (light ? " sun" : " point"));
            const FrameImages ref = render(prepared(input, Method::twolevel), Method::twolevel, 160, 0, light);
            const FrameImages small = render(prepared(input, Method::twolevel), Method::twolevel, 160, 64, light);
            const FrameImages uni = render(prepared(input, Method::uniform), Method::uniform, 160, 0, light);
            const FrameImages brute = render(prepared(input, Method::brute), Method::brute, 160, 64, light);
            EXPECT_GT(count(ref.shadow, 1), 200u);
            EXPECT_GT(count(ref.shadow, 0), 2000u);
            EXPECT_EQ(ref.triangle, small.triangle);
            EXPECT_EQ(ref.shadow, small.shadow) << "max-texture-size 64 changed the shadow";
            EXPECT_EQ(ref.shadow, uni.shadow) << "uniform differs from twolevel";
            EXPECT_EQ(ref.shadow, brute.shadow) << "brute differs from twolevel";
        }
    }
}

TEST_F(Render, SkipSwitchesDoNotChangeTheShadow) {
    const PreparedScene p = prepared(kTeapot, Method::twolevel, 8u);
    const FrameImages ref = render(p, Method::twolevel, 128, 0);
    for (auto tweak : {+[](RenderSettings& s) { s.walk.clip_to_grid = false; },
                       +[](RenderSettings& s) { s.walk.skip_empty_cells = false; },
                       +[](RenderSettings& s) { s.skip_facing_away = false; },
                       +[](RenderSettings& s) { s.walk.specialize = false; },
                       +[](RenderSettings& s) { s.prepass = Prepass::never; }}) {
        EXPECT_EQ(render(p, Method::twolevel, 128, 0, {}, false, tweak).shadow, ref.shadow);
    }
    // The unspecialised shader walks a one-cell grid as a grid: still the same answer.
    const PreparedScene one = prepared(kTeapot, Method::brute);
    EXPECT_EQ(render(one, Method::brute, 96, 0, {}, false, +[](RenderSettings& s) { s.walk.specialize = false; }).shadow,
              render(one, Method::brute, 96, 0).shadow);
}

// The timing floor (walk.trace off) is the same frame without its walk: every pixel the real
// frame traced (lit or shadowed) is lit, every other code and the visible triangles are the
// same. A floor that still traced, or one that dropped the pre-pass's answers, fails.
TEST_F(Render, FrameWithoutShadowRaysKeepsEverythingButTheWalk) {
    const PreparedScene p = prepared(kTeapot, Method::twolevel, 8u);
    for (Prepass pre : {Prepass::automatic, Prepass::never}) {
        SCOPED_TRACE(pre == Prepass::never ? "no pre-pass" : "pre-pass");
        RenderSettings rs;
        rs.width = rs.height = 128;
        rs.camera = frame_camera(p.grid.caster_bounds(), 1.0f);
        rs.light = default_light(p.grid.caster_bounds());
        rs.prepass = pre;
        ShadowRenderer traced(p.gs(), query_texture_limits(), rs);
        rs.walk.trace = false;
        ShadowRenderer floor(p.gs(), query_texture_limits(), rs);
        (void)traced.render();
        (void)floor.render();
        const FrameImages a = traced.read_back(false), b = floor.read_back(false);
        ASSERT_GT(count(a.shadow, 1), 100u);
        EXPECT_EQ(count(b.shadow, 1), 0u);
        EXPECT_EQ(a.triangle, b.triangle);
        for (std::size_t i = 0; i < a.shadow.size(); ++i)
            ASSERT_EQ(b.shadow[i], a.shadow[i] <= 1 ? 0 : a.shadow[i]) << "pixel " << i;
    }
}

// A light above and to the side puts the teapot's shadow on the ground: shadowed ground points see the
// light through the teapot's box, and ground points whose light path crosses the solid middle
// of the body are shadowed.
TEST_F(Render, TeapotShadowLiesWhereTheLightSays) {
    const PreparedScene p = prepared(kTeapot, Method::twolevel);
    const Light light{false, glm::vec3(-5.0f, 0.5f, 4.0f)};
    const FrameImages f = render(p, Method::twolevel, 256, 0, light, true);
    const auto first_ground = static_cast<int32_t>(p.gs().scene.triangles.size() - 2);
    auto crosses = [&](glm::vec3 a, glm::vec3 lo, glm::vec3 hi) {  // segment a -> light vs box
        double t0 = 0.0, t1 = 1.0;
        for (int k = 0; k < 3; ++k) {
            const double d = static_cast<double>(light.value[k]) - a[k];
            if (std::abs(d) < 1e-12) {
                if (a[k] < lo[k] || a[k] > hi[k]) return false;
                continue;
            }
            double ta = (lo[k] - a[k]) / d, tb = (hi[k] - a[k]) / d;
            if (ta > tb) std::swap(ta, tb);
            t0 = std::max(t0, ta);
            t1 = std::min(t1, tb);
        }
        return t0 <= t1;
    };
    const glm::vec3 core_lo(-0.6f, -0.6f, 0.6f), core_hi(0.6f, 0.6f, 1.6f);  // inside the body
    std::size_t ground_shadowed = 0, core_paths = 0;
    for (std::size_t i = 0; i < f.shadow.size(); ++i) {
        if (f.triangle[i] < first_ground) continue;
        const glm::vec3 pos(f.position[3 * i], f.position[3 * i + 1], f.position[3 * i + 2]);
        if (f.shadow[i] == 1) {
            ++ground_shadowed;
            EXPECT_TRUE(crosses(pos, p.grid.caster_bounds().lo, p.grid.caster_bounds().hi)) << "pixel " << i;
        }
        if (crosses(pos, core_lo, core_hi)) {
            ++core_paths;
            EXPECT_EQ(f.shadow[i], 1) << "pixel " << i << " sees the light through the teapot";
        }
    }
    EXPECT_GT(ground_shadowed, 500u);
    EXPECT_GT(core_paths, 200u);
}

TEST_F(Render, ShadowMapIsCloseButNotExact) {
    const FrameImages exact = render(prepared(kTeapot, Method::twolevel), Method::twolevel, 160, 0);
    const FrameImages map = render(prepared(kTeapot, Method::shadowmap), Method::shadowmap, 160, 0);
    std::size_t agree = 0, traced = 0;
    for (std::size_t i = 0; i < exact.shadow.size(); ++i) {
        if (exact.shadow[i] > 1) continue;
        ++traced;
        agree += exact.shadow[i] == map.shadow[i];
    }
    EXPECT_GT(static_cast<double>(agree) / traced, 0.98);
    EXPECT_EQ(exact.triangle, map.triangle);
}

TEST_F(Render, DumpValuesComeFromTheGpu) {
    const PreparedScene p = prepared(kTeapot, Method::twolevel);
    const FrameImages f = render(p, Method::twolevel, 64, 0, {}, true);
    for (std::size_t i = 0; i < f.triangle.size(); ++i) {
        if (f.triangle[i] < 0) {
            EXPECT_EQ(f.shadow[i], 255);
            EXPECT_TRUE(std::isnan(f.position[3 * i]));
        } else {
            EXPECT_LT(f.shadow[i], 3);
            EXPECT_LT(f.triangle[i], static_cast<int32_t>(p.gs().scene.triangles.size()));
        }
    }
    // Row 0 is the top: the camera looks down on the ground, so the bottom rows hit geometry
    // and the top row of this framing shows sky at its corners.
    EXPECT_GE(f.triangle[static_cast<std::size_t>(63 * 64 + 32)], 0);
}

// Positions are not a G-buffer attachment: the shading pass finds each visible point on its
// pixel's view ray, and stores it only in frames rendered to be read back. Such a frame must be
// the frame that is timed (same answers), and each point must be where its pixel looks: on
// its triangle, projecting onto the pixel's centre.
struct PositionAudit {
    std::size_t geometry = 0, inside = 0;
    double worst_px = 0.0;
};

/// Where the recorded points of a `rs` frame lie: how far each projects from its pixel's centre
/// and how many are on their triangles.
PositionAudit audit_positions(const PreparedScene& p, const RenderSettings& rs, const FrameImages& f) {
    const glm::mat4 clip = rs.camera.clip_from_world(static_cast<float>(rs.width) / rs.height, 10.0f);
    PositionAudit a;
    for (int row = 0; row < rs.height; ++row)
        for (int x = 0; x < rs.width; ++x) {
            const std::size_t i = static_cast<std::size_t>(row) * rs.width + x;
            if (f.triangle[i] < 0) continue;
            ++a.geometry;
            const glm::dvec3 q(f.position[3 * i], f.position[3 * i + 1], f.position[3 * i + 2]);
            const glm::vec4 c = clip * glm::vec4(glm::vec3(q), 1.0f);
            const glm::dvec2 window = (glm::dvec2(c.x, c.y) / static_cast<double>(c.w) * 0.5 + 0.5) *
                                      glm::dvec2(rs.width, rs.height);
            const glm::dvec2 centre(x + 0.5, rs.height - 1 - row + 0.5);  // row 0 is the top
            a.worst_px = std::max(a.worst_px, glm::length(window - centre));
            // Barycentric coordinates of q in its triangle, in double.
            const Triangle& t = p.gs().scene.triangles[static_cast<std::size_t>(f.triangle[i])];
            const glm::dvec3 v0(t[0]), e1 = glm::dvec3(t[1]) - v0, e2 = glm::dvec3(t[2]) - v0, w = q - v0;
            const glm::dvec3 n = glm::cross(e1, e2);
            const double area2 = glm::dot(n, n);
            const double b1 = glm::dot(glm::cross(w, e2), n) / area2, b2 = glm::dot(glm::cross(e1, w), n) / area2;
            const double off_plane = std::abs(glm::dot(w, n)) / std::sqrt(area2);
            a.inside += b1 >= -1e-3 && b2 >= -1e-3 && b1 + b2 <= 1.0 + 1e-3 && off_plane <= 1e-5 * scene_diagonal(p.gs().scene);
        }
    return a;
}

TEST_F(Render, RecordedPositionsAreThePixelsVisiblePoints) {
    const PreparedScene p = prepared(kTeapot, Method::twolevel);
    RenderSettings rs;
    rs.width = 200;
    rs.height = 120;  // not square: a swapped aspect would show
    rs.camera = frame_camera(p.grid.caster_bounds(), static_cast<float>(rs.width) / rs.height);
    rs.light = default_light(p.grid.caster_bounds());
    ShadowRenderer r(p.gs(), query_texture_limits(), rs);
    (void)r.render();
    EXPECT_THROW((void)r.read_back(true), std::logic_error);
    const FrameImages shown = r.read_back(false);
    (void)r.render(true);
    const FrameImages f = r.read_back(true);
    EXPECT_EQ(f.shadow, shown.shadow);
    EXPECT_EQ(f.rgba, shown.rgba);

    const PositionAudit a = audit_positions(p, rs, f);
    EXPECT_GT(a.geometry, 10000u);
    EXPECT_LT(a.worst_px, 0.01) << "a visible point off its pixel's centre";
    EXPECT_GE(static_cast<double>(a.inside), 0.999 * static_cast<double>(a.geometry)) << "points off their triangles";

    // The audit bites: rays through the pixels' corners put points half a pixel off.
    rs.shader_dir = test::shader_dir_with_patch("shade.frag", kBroken + "shade_pixel_ray_corner.glsl", "ray_corner");
    ShadowRenderer broken(p.gs(), query_texture_limits(), rs);
    (void)broken.render(true);
    const PositionAudit b = audit_positions(p, rs, broken.read_back(true));
    EXPECT_GT(b.worst_px, 0.5);
    EXPECT_LT(static_cast<double>(b.inside), 0.999 * static_cast<double>(b.geometry));
}

// Shading is the colour only: flat, smooth and smooth without the terminator softening give the
// same shadow code at every pixel (the shadow ray and the facing rule use the geometric
// triangle), while the colours differ where the normals do.
TEST_F(Render, ShadingNeverChangesTheShadows) {
    const PreparedScene p = prepared(kTeapot, Method::twolevel);
    const FrameImages flat = render(p, Method::twolevel, 256, 0, {}, false, [](RenderSettings& s) { s.shading = Shading::flat; });
    const FrameImages smooth = render(p, Method::twolevel, 256, 0, {}, false, [](RenderSettings& s) { s.shading = Shading::smooth; });
    const FrameImages no_fix = render(p, Method::twolevel, 256, 0, {}, false, [](RenderSettings& s) {
        s.shading = Shading::smooth;
        s.terminator_fix = false;
    });
    EXPECT_EQ(flat.shadow, smooth.shadow);
    EXPECT_EQ(flat.shadow, no_fix.shadow);
    const auto differ = [](const FrameImages& a, const FrameImages& b) {
        std::size_t n = 0;
        for (std::size_t i = 0; i < a.rgba.size(); i += 4) n += a.rgba[i] != b.rgba[i] || a.rgba[i + 1] != b.rgba[i + 1];
        return n;
    };
    const std::size_t smoothed = differ(flat, smooth), softened = differ(smooth, no_fix);
    std::cout << "[ shading  ] smooth against flat: " << smoothed << " pixels differ; the terminator softening: " << softened
              << "\n";
    EXPECT_GT(smoothed, 2000u);
    EXPECT_GT(softened, 20u);
}

// A scene format's colours reach the frame: a red box from a .glb is red where it is lit; the
// same scene through a .gsg (no shading data) has the default albedo there.
TEST_F(Render, BaseColoursFromTheFileShadeTheFrame) {
    const auto dir = std::filesystem::path(::testing::TempDir()) / "render_base_colour";
    std::filesystem::create_directories(dir);
    GltfDocument d;
    d.meshes = {box_mesh("red", {-1, 0, -1}, {1, 2, 1}, {0.9f, 0.1f, 0.1f})};
    d.nodes = {{"red", glm::mat4(1.0f), 0, {}}};
    write_gltf(dir / "red.glb", gltf_parts(d), GltfContainer::glb);
    GridRequest r;
    const PreparedScene from_file = prepare_scene(dir / "red.glb", r);
    ASSERT_EQ(from_file.gs().scene.base_color.size(), from_file.gs().scene.triangles.size());
    from_file.grid.save(dir / "red.gsg");
    const PreparedScene from_gsg = prepare_scene(dir / "red.gsg", r);
    ASSERT_TRUE(from_gsg.gs().scene.base_color.empty());
    const auto redness = [](const FrameImages& f) {
        std::size_t lit = 0, red = 0;
        for (std::size_t i = 0; i < f.shadow.size(); ++i) {
            if (f.triangle[i] < 0 || f.triangle[i] >= 12 || f.shadow[i] != 0) continue;
            ++lit;
            red += f.rgba[4 * i] > 3 * f.rgba[4 * i + 1];
        }
        return std::pair{lit, red};
    };
    const auto [lit_file, red_file] = redness(render(from_file, Method::twolevel, 128, 0));
    const auto [lit_gsg, red_gsg] = redness(render(from_gsg, Method::twolevel, 128, 0));
    EXPECT_GT(lit_file, 200u);
    EXPECT_EQ(red_file, lit_file);
    EXPECT_EQ(lit_gsg, lit_file);
    EXPECT_EQ(red_gsg, 0u) << "the default albedo is orange, not red";
}

}  // namespace
}  // namespace gridshadow
