// docs/design.md §2 C5 against the exact reference: zero holes and zero acne outside the ambiguity
// band on every scene, light, texture limit, exact method and numerical stress; and every failure
// of the original experiment, rebuilt as a test-only broken variant, is caught.
//
// GRIDSHADOW_STRESS=thorough widens the stress sweep (CI runs the quick one).
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <random>

#include <fmt/format.h>

#include "empty_reach.hpp"
#include "exact_shadow.hpp"
#include "gl_context.hpp"
#include "grid_builder.hpp"
#include "scene_textures.hpp"
#include "segment_tracer.hpp"
#include "shader_program.hpp"
#include "verification_scenes.hpp"

namespace gridshadow {
namespace {

using test::render_and_check;
using test::VerifyRun;

const std::string kBroken = std::string(GRIDSHADOW_SOURCE_DIR) + "/tests/broken/";

bool thorough() {
    const char* s = std::getenv("GRIDSHADOW_STRESS");
    return s && std::string(s) == "thorough";
}

class Verification : public ::testing::Test {
protected:
    static void SetUpTestSuite() { context_ = create_context({}); }
    static void TearDownTestSuite() { context_.reset(); }
    static inline std::unique_ptr<GlContext> context_;
};

std::string describe(const CheckReport& r) {
    return fmt::format("traced {} holes {} (largest cluster {}) acne {} facing-wrong {} unfinished {} ambiguous {}; "
                       "walk holes {} acne {} (ray band {}); origin holes {} acne {}, wrong side {}, beyond a caster {}",
                       r.traced, r.holes, r.largest_hole_cluster, r.acne, r.facing_wrong, r.unfinished, r.ambiguous,
                       r.walk_holes, r.walk_acne, r.walk_ambiguous, r.origin_holes, r.origin_acne, r.origin_wrong_side,
                       r.origin_beyond_caster);
}

// The band's share of traced pixels depends on the scene: thin slivers and far offsets put more
// pixels within it, exactly grazing lights put whole faces in it. Holes and acne never.
void expect_exact(const CheckReport& r, double max_ambiguous = 0.02, std::size_t min_traced = 1000) {
    EXPECT_TRUE(r.passed()) << describe(r);
    EXPECT_GT(r.traced, min_traced);
    EXPECT_LE(static_cast<double>(r.ambiguous), max_ambiguous * static_cast<double>(r.traced)) << describe(r);
}

TEST_F(Verification, EveryScenLightLimitAndMethodIsExact) {
    for (const std::string name : {"teapot", "five_cubes", "slivers", "sheet", "touching", "stadium"}) {
        const SceneGeometry scene = test::verification_scene(name);
        BuildReport report;
        BuildOptions opt;
        opt.budget = 16;
        const TwoLevelGrid grid = build_grid(scene, opt, report);
        const Bounds b = test::focus_bounds(scene);
        const glm::ivec3 res = grid.coarse.resolution;
        std::vector<std::pair<std::string, Light>> lights = {
            {"default point", default_light(b)},
            {"directional", Light{true, glm::vec3(-0.4f, 0.7f, 1.0f)}},
            // Exactly on a grid corner (the grid's top face) and on an interior cell plane.
            {"on a cell corner", Light{false, cell_min_corner(grid.coarse, glm::ivec3(res.x / 2, res.y / 3, res.z))}},
            {"on a cell plane", Light{false, glm::vec3(cell_min_corner(grid.coarse, glm::ivec3(res.x / 3, 0, 0)).x,
                                                       b.center().y, b.hi.z + 2.0f * (b.hi.z - b.lo.z))}},
            // Inside the grid box, beside the casters.
            {"inside the grid", Light{false, glm::vec3(b.hi.x - 0.02f * (b.hi.x - b.lo.x), b.lo.y + 0.03f * (b.hi.y - b.lo.y),
                                                       b.lo.z + 0.9f * (b.hi.z - b.lo.z))}},
        };
        for (const auto& [light_name, light] : lights) {
            for (int max_tex : {0, 64}) {
                for (Method m : {Method::twolevel, Method::uniform, Method::bvh}) {
                    if (max_tex == 64 && m == Method::uniform) continue;
                    SCOPED_TRACE(fmt::format("{} / {} / max texture {} / {}", name, light_name, max_tex, method_name(m)));
                    VerifyRun run;
                    run.method = m;
                    run.max_texture_size = max_tex;
                    run.light = light;
                    expect_exact(render_and_check(scene, run));
                }
            }
        }
        SCOPED_TRACE(name + " / brute");
        VerifyRun brute;
        brute.method = Method::brute;
        brute.size = 64;
        expect_exact(render_and_check(scene, brute));
    }
}

// The accuracy requirement: the ambiguity band holds under 0.05 % of the teapot's traced pixels.
TEST_F(Verification, TeapotAmbiguityBandIsTight) {
    VerifyRun run;
    run.size = 512;
    const CheckReport r = render_and_check(test::verification_scene("teapot"), run);
    expect_exact(r, 0.0005, 100000);
}

TEST_F(Verification, CameraLookingAlongTheGround) {
    const SceneGeometry scene = test::verification_scene("teapot");
    const Bounds b = caster_bounds(scene);
    VerifyRun run;
    run.size = 192;
    Camera c;
    // Eye just above the ground, looking along it at the teapot: the ground is seen at grazing
    // angles all the way to the horizon.
    c.eye = glm::vec3(b.hi.x + 1.2f * (b.hi.x - b.lo.x), b.center().y + 0.3f, 0.15f);
    c.target = glm::vec3(b.center().x, b.center().y, 0.6f);
    run.camera = c;
    run.light = Light{false, glm::vec3(-4.0f, -3.0f, 6.0f)};
    expect_exact(render_and_check(scene, run), 0.01);
}

TEST_F(Verification, NumericalStress) {
    struct Transform {
        glm::dvec3 translate;
        double scale;
        double degrees;
    };
    std::vector<Transform> transforms = {{{1e3, -2e3, 5e2}, 1.0, 37.0}, {{0, 0, 0}, 1e-4, 0.0}, {{3e5, 1e5, -2e5}, 100.0, 12.0}};
    if (thorough())
        transforms.insert(transforms.end(), {{{1e4, 1e4, 1e4}, 1.0, 0.0}, {{1e6, -1e6, 2e6}, 1000.0, 58.0},
                                             {{0, 0, 0}, 1e4, 73.0}, {{-5e5, 0, 0}, 10.0, 121.0}, {{1, 2, 3}, 1e-3, 201.0}});
    const std::vector<std::string> scenes = thorough() ? std::vector<std::string>{"teapot", "sheet", "touching", "slivers"}
                                                       : std::vector<std::string>{"teapot", "sheet"};
    for (const std::string& name : scenes) {
        const SceneGeometry base = test::verification_scene(name);
        const Bounds b0 = caster_bounds(base);
        for (const Transform& t : transforms) {
            SCOPED_TRACE(fmt::format("{} translated ({}, {}, {}) scaled {} rotated {}", name, t.translate.x, t.translate.y,
                                     t.translate.z, t.scale, t.degrees));
            const SceneGeometry scene = test::transformed(base, t.translate, t.scale, t.degrees);
            VerifyRun run;
            // The base scene's view and light, transformed with it: every transform sees the
            // same picture, never the ground's underside.
            const Camera c0 = frame_camera(test::focus_bounds(base), 1.0f);
            Camera c = c0;
            c.eye = test::transform_point(c0.eye, t.translate, t.scale, t.degrees);
            c.target = test::transform_point(c0.target, t.translate, t.scale, t.degrees);
            c.up = test::transform_direction(c0.up, t.degrees);
            run.camera = c;
            const Light l0 = default_light(b0);
            run.light = Light{false, test::transform_point(l0.value, t.translate, t.scale, t.degrees)};
            expect_exact(render_and_check(scene, run), 0.05);
            // Rays parallel to an axis (the one nearest the transformed up), and a light grazing
            // the ground.
            const glm::vec3 up = test::transform_direction(glm::vec3(0, 0, 1), t.degrees);
            glm::vec3 axis(0.0f);
            const int k = std::abs(up.x) > std::abs(up.y) ? (std::abs(up.x) > std::abs(up.z) ? 0 : 2)
                                                          : (std::abs(up.y) > std::abs(up.z) ? 1 : 2);
            axis[k] = up[k] > 0.0f ? 1.0f : -1.0f;
            run.light = Light{true, axis};
            expect_exact(render_and_check(scene, run), 0.05);
            run.light = Light{true, test::transform_direction(glm::vec3(1.0f, 0.3f, 0.03f), t.degrees)};
            expect_exact(render_and_check(scene, run), 0.05, 100);
        }
    }
}

TEST_F(Verification, GeometryOnCellPlanes) {
    // Two touching cubes span x in [-0.5, 1.5]: with two cells per axis the middle plane is their
    // shared face x = 0.5, and the cubes' other faces lie on the grid box's planes' neighbours.
    const SceneGeometry scene = test::verification_scene("touching");
    for (int res : {2, 4}) {
        VerifyRun run;
        run.method = Method::uniform;
        run.uniform_resolution = res;
        SCOPED_TRACE(res);
        expect_exact(render_and_check(scene, run));
        run.light = Light{true, glm::vec3(1.0f, 0.2f, 1.0f)};
        expect_exact(render_and_check(scene, run));
        // Exactly parallel to two faces of each cube: those faces are grazing, all ambiguous,
        // and still nothing is wrong.
        run.light = Light{true, glm::vec3(1.0f, 0.0f, 1.0f)};
        expect_exact(render_and_check(scene, run), 0.3);
    }
}

// Closed meshes probed from inside: every ray must hit.
TEST_F(Verification, RaysFromInsideClosedMeshesAlwaysHit) {
    for (double offset : {0.0, 1e3, 1e5}) {
        const SceneGeometry scene = test::transformed(test::verification_scene("five_cubes"), glm::dvec3(offset), 1.0, 0.0);
        GridScene gs{scene, {}};
        BuildReport report;
        gs.grid = build_grid(scene, BuildOptions{}, report);
        // The first cube spans [-0.5, 0.5]^2 x [0, 1] before the offset.
        std::mt19937 rng(4);
        std::uniform_real_distribution<float> u(0.02f, 0.98f), far(-20.0f, 20.0f);
        std::vector<ShadowRay> rays;
        for (int i = 0; i < 5000; ++i) {
            ShadowRay r;
            r.origin = glm::vec3(glm::dvec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng)) + glm::dvec3(offset));
            const glm::vec3 target = glm::vec3(glm::dvec3(far(rng), far(rng), far(rng)) + glm::dvec3(offset));
            r.dir = target - r.origin;
            rays.push_back(r);
        }
        SegmentTracer gpu(gs, query_texture_limits().capped(64));
        const auto got = gpu.trace(rays);
        std::size_t misses = 0;
        for (uint8_t g : got) misses += g != 1;
        EXPECT_EQ(misses, 0u) << "offset " << offset;
    }
}

// ---- The detectors bite: each broken variant must be caught. -------------------------------

// Jumps through empty space, forced on where the rule leaves them off (every scene, both grid
// methods, far from the origin too), are exact; a jump one cell too long punches holes.
// Walks cut by a loop cap (emulated: 40 iterations per pixel, so most walks are cut, the long ones
// many times) and continued by resume passes: exact on every verification scene. Cut walks that
// no pass resumes are counted as unfinished, an error, whatever the reference says there.
TEST_F(Verification, CutWalksResumedExactly) {
    for (const std::string name : {"teapot", "five_cubes", "slivers", "stadium"}) {
        for (Method m : {Method::twolevel, Method::uniform}) {
            SCOPED_TRACE(fmt::format("{} / {}", name, method_name(m)));
            VerifyRun run;
            run.method = m;
            run.budget = 8;
            run.emulate_loop_cap = 40;
            unsigned left = 1;
            run.gpu_unfinished = &left;
            expect_exact(render_and_check(test::verification_scene(name), run));
            EXPECT_EQ(left, 0u);
        }
    }
    VerifyRun broken_run;
    broken_run.budget = 8;
    broken_run.emulate_loop_cap = 7;
    broken_run.shader_dir = test::shader_dir_with_patch("traverse.glsl", kBroken + "traverse_resume_nothing.glsl",
                                                        "resume_nothing");
    unsigned counted = 0;
    broken_run.gpu_unfinished = &counted;
    const CheckReport broken = render_and_check(test::verification_scene("teapot"), broken_run);
    std::cout << "[ broken   ] " << ::testing::UnitTest::GetInstance()->current_test_info()->name() << ": "
              << describe(broken) << "\n";
    EXPECT_GT(broken.unfinished, broken.traced / 20) << describe(broken);
    // The renderer's own count (the viewer's HUD, --json) is the frame's code-3 pixels.
    EXPECT_EQ(counted, broken.unfinished);
    EXPECT_FALSE(broken.passed());
}

TEST_F(Verification, EmptySpaceJumpsAreExact) {
    const auto force_jumps = [](GridScene& gs) { gs.grid.empty_reach = compute_empty_reach(gs.grid); };
    for (const std::string name : {"teapot", "five_cubes", "slivers", "sheet", "touching", "stadium"}) {
        const SceneGeometry scene = test::verification_scene(name);
        for (Method m : {Method::twolevel, Method::uniform}) {
            for (bool directional : {false, true}) {
                SCOPED_TRACE(fmt::format("{} / {} / {}", name, method_name(m), directional ? "directional" : "point"));
                VerifyRun run;
                run.method = m;
                run.budget = 8;
                run.edit_grid = force_jumps;
                if (directional) run.light = Light{true, glm::vec3(-0.4f, 0.7f, 1.0f)};
                expect_exact(render_and_check(scene, run));
            }
        }
    }
    const SceneGeometry far = test::transformed(test::verification_scene("teapot"), glm::dvec3(3e5, 1e5, -2e5), 100.0, 12.0);
    VerifyRun run;
    run.budget = 8;
    run.edit_grid = force_jumps;
    run.light = Light{true, glm::vec3(1.0f, 0.3f, 0.03f)};
    expect_exact(render_and_check(far, run), 0.05, 100);
    run.light = std::nullopt;
    expect_exact(render_and_check(far, run), 0.05);
    VerifyRun broken_run;
    broken_run.budget = 8;
    broken_run.size = 192;
    broken_run.edit_grid = force_jumps;
    broken_run.shader_dir = test::shader_dir_with_patch("traverse.glsl", kBroken + "traverse_jump_one_too_far.glsl",
                                                        "jump_one_too_far");
    const CheckReport broken = render_and_check(test::verification_scene("teapot"), broken_run);
    std::cout << "[ broken   ] " << ::testing::UnitTest::GetInstance()->current_test_info()->name() << ": "
              << describe(broken) << "\n";
    EXPECT_GT(broken.holes, 0u) << describe(broken);
    EXPECT_FALSE(broken.passed());
}

// The BVH peer's boxes are tight (exact float bounds, spatial splits rounded outward), its slab
// test conservative: the frames above are exact. Every box one ulp smaller punches holes, all of
// them the walk's.
TEST_F(Verification, CatchesABvhWhoseBoxesAreOneUlpSmall) {
    const SceneGeometry scene = test::verification_scene("touching");
    VerifyRun run;
    run.method = Method::bvh;
    run.size = 192;
    expect_exact(render_and_check(scene, run));
    run.edit_grid = [](GridScene& gs) {
        for (BvhNode& n : gs.bvh.nodes)
            for (int k = 0; k < 2; ++k)
                for (float* axis : {n.x, n.y, n.z}) {
                    axis[2 * k] = std::nextafter(axis[2 * k], INFINITY);
                    axis[2 * k + 1] = std::nextafter(axis[2 * k + 1], -INFINITY);
                }
    };
    const CheckReport broken = render_and_check(scene, run);
    std::cout << "[ broken   ] " << ::testing::UnitTest::GetInstance()->current_test_info()->name() << ": "
              << describe(broken) << "\n";
    EXPECT_GT(broken.holes, 0u) << describe(broken);
    EXPECT_EQ(broken.walk_holes, broken.holes) << describe(broken);
    EXPECT_FALSE(broken.passed());
}

TEST_F(Verification, CatchesAGridThatDropsOneTriangleFromOneCell) {
    const SceneGeometry scene = test::verification_scene("sheet");
    VerifyRun run;
    run.size = 192;
    run.budget = 64;  // large leaves: many sheet triangles lie in one cell only
    run.light = Light{false, glm::vec3(0.1f, 0.05f, 6.0f)};
    expect_exact(render_and_check(scene, run));
    run.edit_grid = [](GridScene& gs) {
        // Drop, from the one cell that lists it, the sheet triangle nearest the sheet's middle
        // among those listed exactly once (a triangle also listed in a neighbour on the ray's
        // path would still be found there: every triangle is tested on the whole segment).
        TwoLevelGrid& g = gs.grid;
        std::vector<int> listed(gs.scene.triangles.size(), 0);
        for (uint32_t r : g.references) ++listed[r];
        int best = -1;
        float best_d = INFINITY;
        for (std::size_t t = 0; t + 3 < gs.scene.triangles.size(); ++t) {  // sheet triangles come first
            if (listed[t] != 1 || t >= 512) continue;
            const Triangle& tri = gs.scene.triangles[t];
            const glm::vec3 c = (tri[0] + tri[1] + tri[2]) / 3.0f;
            const float d = glm::length(glm::vec2(c) - glm::vec2(0.1f, 0.05f));
            if (d < best_d) best_d = d, best = static_cast<int>(t);
        }
        ASSERT_GE(best, 0);
        for (CellRecord& cell : g.cells) {
            if ((cell.count & kSubgridFlag) || cell.count == 0) continue;
            auto first = g.references.begin() + cell.begin, last = first + cell.count;
            auto it = std::find(first, last, static_cast<uint32_t>(best));
            if (it == last) continue;
            std::rotate(first, it, it + 1);  // move it to the front, then skip it
            ++cell.begin;
            --cell.count;
            return;
        }
    };
    const CheckReport broken = render_and_check(scene, run);
    std::cout << "[ broken   ] " << ::testing::UnitTest::GetInstance()->current_test_info()->name() << ": "
              << describe(broken) << "\n";
    EXPECT_GT(broken.holes, 0u) << describe(broken);
    // The walk missed what the traced segments cross: the walk's error, not the origins'.
    EXPECT_EQ(broken.walk_holes, broken.holes) << describe(broken);
    EXPECT_EQ(broken.origin_holes, 0u) << describe(broken);
    EXPECT_GT(broken.largest_hole_cluster, 3u) << "a triangle-shaped hole, not a stray pixel";
    EXPECT_FALSE(broken.passed());
}

TEST_F(Verification, CatchesAFixedAbsoluteEpsilonAtALargeOffset) {
    const SceneGeometry scene = test::transformed(test::verification_scene("teapot"), glm::dvec3(1e5, 1e5, 0.0), 10.0, 0.0);
    VerifyRun run;
    run.size = 160;
    const Bounds b = caster_bounds(scene);
    run.light = default_light(b);
    expect_exact(render_and_check(scene, run));
    run.shader_dir = test::shader_dir_with_patch("offset.glsl", kBroken + "offset_fixed_epsilon.glsl", "fixed_epsilon");
    const CheckReport broken = render_and_check(scene, run);
    std::cout << "[ broken   ] " << ::testing::UnitTest::GetInstance()->current_test_info()->name() << ": "
              << describe(broken) << "\n";
    EXPECT_GT(broken.acne, 0u) << describe(broken);
    // The walk was right about the segments it was given: the origins made the acne.
    EXPECT_EQ(broken.walk_holes + broken.walk_acne, 0u) << describe(broken);
    EXPECT_EQ(broken.origin_acne, broken.acne) << describe(broken);
}

// Exact on a driver whose division is not correctly rounded (docs/design.md §2 C6): every division
// and reciprocal of the walk, the watertight test and the visible point moved by 3 ulps — all up,
// all down, or scattered per operation (tests/broken/inexact_division.glsl) — and every scene of
// the suite still has 0 holes, 0 acne and 0 walk errors on the segments it traced (that the same
// model catches grids without margins: Render.GpuWalkCoversUnderDivisionError).
TEST_F(Verification, ExactUnderThreeUlpsOfDivisionError) {
    auto model = [](int ulps, int mode) {
        return test::shader_dir_with_patches(kBroken + "inexact_division.glsl", fmt::format("division_{}_{}", ulps, mode),
                                             {{"@ULPS@", std::to_string(ulps)}, {"@MODE@", std::to_string(mode)}});
    };
    for (const std::string name : {"teapot", "five_cubes", "slivers", "sheet", "touching", "stadium"}) {
        const SceneGeometry scene = test::verification_scene(name);
        for (int mode : {0, 1, 2}) {
            SCOPED_TRACE(fmt::format("{} / mode {}", name, mode));
            VerifyRun run;
            run.shader_dir = model(3, mode);
            expect_exact(render_and_check(scene, run));
            run.light = Light{true, glm::vec3(-0.4f, 0.7f, 1.0f)};
            expect_exact(render_and_check(scene, run));
        }
    }
}

// Every origin lies on the visible side of its own triangle (exactly), even seen from 300 scene
// sizes away through a narrow lens, where the view ray's point is off its plane by ulps of the
// camera's distance: the Newton step puts it back before the offset. Without the step origins
// fall behind their triangles.
TEST_F(Verification, OriginsAreAboveTheirTrianglesFromAfar) {
    const SceneGeometry scene = test::verification_scene("teapot");
    const Bounds b = caster_bounds(scene);
    VerifyRun run;
    run.size = 160;
    Camera c;
    c.target = b.center();
    c.eye = b.center() + 300.0f * glm::length(b.hi - b.lo) * glm::normalize(glm::vec3(0.6f, -0.7f, 0.4f));
    c.fov_y_degrees = 0.25f;
    run.camera = c;
    const CheckReport ok = render_and_check(scene, run);
    expect_exact(ok);
    EXPECT_EQ(ok.origin_wrong_side, 0u) << describe(ok);
    run.shader_dir = test::shader_dir_with_patch("gridshadow_include.glsl", kBroken + "shade_no_newton_step.glsl", "no_newton_step");
    const CheckReport broken = render_and_check(scene, run);
    std::cout << "[ broken   ] " << ::testing::UnitTest::GetInstance()->current_test_info()->name() << ": "
              << describe(broken) << "\n";
    EXPECT_GT(broken.origin_wrong_side, 0u) << describe(broken);
}

// The frame's pre-pass answers the pixels whose ray misses the grid box; one that also answers
// the ground pixels whose ray crosses the box from outside punches holes into the shadow.
TEST_F(Verification, CatchesAPrepassThatDropsRaysFromOutsideTheGrid) {
    const SceneGeometry scene = test::verification_scene("teapot");
    VerifyRun run;
    run.size = 160;
    expect_exact(render_and_check(scene, run));
    run.shader_dir = test::shader_dir_with_patch("traverse.glsl", kBroken + "traverse_prepass_origin_only.glsl",
                                                 "prepass_origin_only");
    const CheckReport broken = render_and_check(scene, run);
    std::cout << "[ broken   ] " << ::testing::UnitTest::GetInstance()->current_test_info()->name() << ": "
              << describe(broken) << "\n";
    EXPECT_GT(broken.holes, 0u) << describe(broken);
}

TEST_F(Verification, CatchesNormalizedFloatTexelCoordinates) {
    const SceneGeometry scene = test::verification_scene("teapot");
    VerifyRun run;
    run.size = 160;
    run.max_texture_size = 64;  // pages: the paged path is where the coordinates are used
    expect_exact(render_and_check(scene, run));
    run.shader_dir = test::shader_dir_with_patch("fetch.glsl", kBroken + "fetch_normalized_coordinates.glsl", "normalized");
    const CheckReport broken = render_and_check(scene, run);
    std::cout << "[ broken   ] " << ::testing::UnitTest::GetInstance()->current_test_info()->name() << ": "
              << describe(broken) << "\n";
    EXPECT_FALSE(broken.passed()) << describe(broken);
}

TEST_F(Verification, CatchesASamplerArrayIndexedPerPixel) {
    const SceneGeometry scene = test::verification_scene("teapot");
    VerifyRun run;
    run.size = 256;
    run.max_texture_size = 128;  // several pages of reference records (and cluster boxes), at most 16
    expect_exact(render_and_check(scene, run));
    run.shader_dir = test::shader_dir_with_patch("fetch.glsl", kBroken + "fetch_sampler_array.glsl", "sampler_array");
    // One GL_TEXTURE_2D per reference-record page, bound to u_ref_pages[k] (test-only, units 12 .. 27).
    static std::vector<GLuint> pages;
    run.extra_bindings = [](const ShaderProgram& program, const PackedScene& packed) {
        const TextureLayout& l = packed.ref_tris.layout;
        ASSERT_EQ(l.storage, TextureStorage::array2d);
        ASSERT_LE(l.layers, 16);
        if (pages.empty()) {
            pages.resize(static_cast<std::size_t>(l.layers));
            glGenTextures(l.layers, pages.data());
            const std::size_t per_page = static_cast<std::size_t>(l.width()) * l.height() * 4;
            for (int k = 0; k < l.layers; ++k) {
                glBindTexture(GL_TEXTURE_2D, pages[static_cast<std::size_t>(k)]);
                glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
                glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
                glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, l.width(), l.height(), 0, GL_RGBA, GL_FLOAT,
                             packed.ref_tris.words.data() + per_page * static_cast<std::size_t>(k));
            }
        }
        for (int k = 0; k < 16; ++k) {
            glActiveTexture(static_cast<GLenum>(GL_TEXTURE12 + k));
            glBindTexture(GL_TEXTURE_2D, pages[static_cast<std::size_t>(std::min(k, l.layers - 1))]);
            program.set(fmt::format("u_ref_pages[{}]", k), 12 + k);
        }
        glActiveTexture(GL_TEXTURE0);
    };
    const CheckReport broken = render_and_check(scene, run);
    std::cout << "[ broken   ] " << ::testing::UnitTest::GetInstance()->current_test_info()->name() << ": "
              << describe(broken) << "\n";
    glDeleteTextures(static_cast<GLsizei>(pages.size()), pages.data());
    pages.clear();
    EXPECT_FALSE(broken.passed()) << describe(broken);
}

// A non-watertight test on shared edges: segments through the sheet's vertices and edge
// midpoints, built exactly (dyadic coordinates), decided by the exact reference.
TEST_F(Verification, CatchesANonWatertightTriangleTestOnSharedEdges) {
    const SceneGeometry scene = test::verification_scene("sheet");
    GridScene gs{scene, {}};
    BuildReport report;
    gs.grid = build_grid(scene, BuildOptions{}, report);
    std::vector<ShadowRay> rays;
    std::vector<glm::vec3> ends;
    const glm::vec3 d(0.125f, 0.0625f, 1.0f);  // dyadic: p - d and p + d are exact
    for (int j = 1; j < 16; ++j)
        for (int i = 1; i < 16; ++i) {
            const float x = i / 8.0f - 1.0f, y = j / 8.0f - 1.0f;
            const float z = 1.0f + static_cast<float>((i * 7 + j * 3) % 5) / 16.0f;
            const float zx = 1.0f + static_cast<float>(((i + 1) * 7 + j * 3) % 5) / 16.0f;
            for (const glm::vec3 target : {glm::vec3(x, y, z), glm::vec3(x + 1.0f / 16.0f, y, 0.5f * (z + zx))}) {
                ShadowRay r;
                r.origin = target - d;
                r.dir = 2.0f * d;  // ends at target + d
                rays.push_back(r);
            }
        }
    const ExactShadowReference exact(scene, false, glm::dvec3(0.0));
    auto misses = [&](const std::optional<std::filesystem::path>& dir) {
        SegmentTracer gpu(gs, query_texture_limits(), {.shader_dir = dir});
        const auto got = gpu.trace(rays);
        std::size_t wrong = 0, blocked = 0;
        for (std::size_t i = 0; i < rays.size(); ++i) {
            const ExactShadowReference seg(scene, false, glm::dvec3(rays[i].origin + rays[i].dir));
            const bool ref = seg.blocked(glm::dvec3(rays[i].origin), -1);
            blocked += ref;
            wrong += (got[i] == 1) != ref;
        }
        EXPECT_EQ(blocked, rays.size()) << "every segment passes through the sheet";
        return wrong;
    };
    EXPECT_EQ(misses(std::nullopt), 0u);
    const auto broken_dir = test::shader_dir_with({{"intersect.glsl", kBroken + "intersect_moller_trumbore.glsl"}}, "mt");
    const std::size_t broken_misses = misses(broken_dir);
    std::cout << "[ broken   ] CatchesANonWatertightTriangleTestOnSharedEdges: " << broken_misses << " of "
              << rays.size() << " segments wrong\n";
    EXPECT_GT(broken_misses, 0u);
}

}  // namespace
}  // namespace gridshadow

namespace gridshadow {
namespace {

// Not a test: prints the table of docs/accuracy.md. Run with
//   gridshadow_verify_tests --gtest_also_run_disabled_tests --gtest_filter=*AccuracyTable*
TEST_F(Verification, DISABLED_AccuracyTable) {
    struct Transform {
        const char* name;
        glm::dvec3 translate;
        double scale;
        double degrees;
    };
    const Transform transforms[] = {{"identity", {0, 0, 0}, 1.0, 0.0},
                                    {"+1e3, rotated 37°", {1e3, -2e3, 5e2}, 1.0, 37.0},
                                    {"+1e5 (x)", {1e5, 0, 0}, 1.0, 0.0},
                                    {"+1e5 (x), ×10", {1e5, 0, 0}, 10.0, 0.0},
                                    {"+1e6, ×1e3, rotated 58°", {1e6, -1e6, 2e6}, 1e3, 58.0},
                                    {"×1e-4", {0, 0, 0}, 1e-4, 0.0},
                                    {"×1e4, rotated 73°", {0, 0, 0}, 1e4, 73.0}};
    const int size = 384;
    std::cout << "| scene | transform | texture limit | method | traced | holes | acne | facing-rule errors | walk errors | "
                 "origin errors | origins beyond the band | ambiguous | ambiguous % | farthest origin, ulps | smallest exact band, ulps |\n"
              << "| --- | --- | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
    for (const std::string name : {"teapot", "five_cubes", "slivers", "sheet", "touching", "stadium", "rock"}) {
        const SceneGeometry base = test::verification_scene(name);
        const Light l0 = default_light(caster_bounds(base));
        for (const Transform& t : transforms) {
            const SceneGeometry scene = test::transformed(base, t.translate, t.scale, t.degrees);
            for (int max_tex : {0, 64}) {
                for (Method m : {Method::twolevel, Method::bvh, Method::uniform, Method::brute}) {
                    if (m == Method::bvh && max_tex != 0) continue;
                    if ((m == Method::uniform || m == Method::brute) && (max_tex != 0 || std::string(t.name) != "identity"))
                        continue;
                    VerifyRun run;
                    run.size = m == Method::brute ? 128 : size;
                    run.method = m;
                    run.max_texture_size = max_tex;
                    run.light = Light{false, test::transform_point(l0.value, t.translate, t.scale, t.degrees)};
                    const FrameDump dump = test::render_dump(scene, run);
                    const CheckReport r = check_dump(dump, run.check);
                    // The smallest band (of these) with no error: one frame judged at each.
                    double smallest = 0.0;
                    for (double band : {2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0, 32.0, 48.0, 64.0, 128.0}) {
                        CheckOptions o = run.check;
                        o.surface_ulps = band;
                        if (check_dump(dump, o).passed()) {
                            smallest = band;
                            break;
                        }
                    }
                    std::cout << fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.3f} | {:.1f} | {} |\n",
                                             name, t.name, max_tex ? max_tex : 16384, method_name(m), r.traced, r.holes,
                                             r.acne, r.facing_wrong, r.walk_holes + r.walk_acne,
                                             r.origin_holes + r.origin_acne, r.origin_beyond_band, r.ambiguous,
                                             100.0 * r.ambiguous / std::max<std::size_t>(1, r.traced),
                                             r.origin_distance_max_ulps, smallest > 0.0 ? fmt::format("{:g}", smallest) : "> 128");
                }
            }
        }
    }
}

}  // namespace
}  // namespace gridshadow
