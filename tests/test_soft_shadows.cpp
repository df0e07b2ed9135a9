// Soft shadows from area lights (docs/design.md §9, docs/accuracy.md "Soft shadows"; the sample
// sequence's own properties: test_light_samples.cpp): every sample of every pixel is exact against
// the CGAL reference, the image converges to the true visibility, and each broken variant (samples
// from another sequence, a beam test one delta too small, a loop cap nobody notices) is caught.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "exact_shadow.hpp"
#include "gl_context.hpp"
#include "light_samples.hpp"
#include "verification_scenes.hpp"

namespace gridshadow {
namespace {

using test::render_and_check_soft;
using test::VerifyRun;

const std::string kBroken = std::string(GRIDSHADOW_SOURCE_DIR) + "/tests/broken/";

std::string describe(const SoftCheckReport& r) {
    return fmt::format("sampled {} (beam lit {} shadowed {} traced {}), samples checked {}: holes {} acne {} ambiguous {}; "
                       "counts wrong {}, codes wrong {}, beam lit wrong {}, beam shadowed wrong {}, first samples "
                       "mismatched {}, facing wrong {}, unfinished {}, origin wrong side {}, beyond a caster {}, beyond the band {} "
                       "(farthest {:.2f} ulps of S)",
                       r.sampled_pixels, r.beam_lit, r.beam_shadowed, r.sampled, r.samples_checked, r.sample_holes,
                       r.sample_acne, r.samples_ambiguous, r.count_wrong, r.code_wrong, r.beam_lit_wrong,
                       r.beam_shadowed_wrong, r.first_sample_mismatches, r.facing_wrong, r.unfinished,
                       r.origin_wrong_side, r.origin_beyond_caster, r.origin_beyond_band, r.origin_distance_max_ulps);
}

void expect_exact(const SoftCheckReport& r, std::size_t min_sampled = 1000) {
    std::cout << fmt::format("[ origins  ] {} samples a pixel: farthest origin {:.2f} ulps of S\n", r.samples,
                             r.origin_distance_max_ulps);
    EXPECT_TRUE(r.passed()) << describe(r);
    EXPECT_GT(r.sampled_pixels, min_sampled) << describe(r);
    // Every sample of the first 64 judged one by one.
    EXPECT_EQ(r.samples_checked, r.sampled_pixels * static_cast<std::size_t>(std::min(r.samples, 64))) << describe(r);
    EXPECT_LE(static_cast<double>(r.samples_ambiguous), 0.001 * static_cast<double>(r.samples_checked)) << describe(r);
    // Every pixel whose samples were traced had its first sample regenerated bit for bit.
    EXPECT_EQ(r.first_samples_compared, r.sampled) << describe(r);
}

// The three area lights around the default light of `b`, their size 5 % of its diagonal.
std::vector<std::pair<std::string, Light>> area_lights(const Bounds& b) {
    const Light point = default_light(b);
    const float size = 0.05f * b.diagonal();
    Light sphere{false, point.value, LightShape::sphere, size};
    Light rect{false, point.value - glm::vec3(size, 0.5f * size, 0.0f), LightShape::rect, 0.0f,
               glm::vec3(2.0f * size, 0.0f, 0.0f), glm::vec3(0.0f, 1.2f * size, 0.4f * size)};
    Light sun{true, point.value - b.center(), LightShape::sun, glm::radians(2.0f)};
    return {{"sphere", sphere}, {"rect", rect}, {"sun", sun}};
}

// ---- On the driver: every sample exact ----

class SoftShadows : public ::testing::Test {
protected:
    static void SetUpTestSuite() { context_ = create_context({}); }
    static void TearDownTestSuite() { context_.reset(); }
    static inline std::unique_ptr<GlContext> context_;
};

TEST_F(SoftShadows, EveryShapeSceneAndMethodIsExactPerSample) {
    for (const std::string name : {"teapot", "five_cubes", "stadium", "touching"}) {
        const SceneGeometry scene = test::verification_scene(name);
        for (const auto& [light_name, light] : area_lights(test::focus_bounds(scene))) {
            for (Method m : {Method::twolevel, Method::uniform, Method::bvh}) {
                SCOPED_TRACE(fmt::format("{} / {} / {}", name, light_name, method_name(m)));
                VerifyRun run;
                run.method = m;
                run.size = 80;
                run.light = light;
                const SoftCheckReport r = render_and_check_soft(scene, run);
                expect_exact(r);
                if (m == Method::twolevel) {
                    EXPECT_GT(r.beam_lit, 0u) << describe(r);
                }
                if (m == Method::bvh) {
                    EXPECT_EQ(r.beam_lit + r.beam_shadowed, 0u) << describe(r);  // no beam test there
                }
            }
        }
    }
}

// Past the 64 answers a dump holds, the count alone is judged; 100 samples from sample 37 on.
TEST_F(SoftShadows, ManySamplesFromAnOffsetAreExact) {
    const SceneGeometry scene = test::verification_scene("teapot");
    VerifyRun run;
    run.size = 64;
    run.samples = 100;
    run.first_sample = 37;
    run.light = area_lights(test::focus_bounds(scene))[0].second;
    expect_exact(render_and_check_soft(scene, run));
}

// The beam test answers exactly what sampling answers: without it, the same visibility.
TEST_F(SoftShadows, TheBeamTestChangesNoAnswer) {
    const SceneGeometry scene = test::verification_scene("stadium");
    VerifyRun run;
    run.size = 96;
    run.light = area_lights(test::focus_bounds(scene))[0].second;
    const FrameDump with = test::render_dump(scene, run);
    run.beam_test = false;
    const FrameDump without = test::render_dump(scene, run);
    std::size_t decided = 0;
    for (std::size_t i = 0; i < with.frame.shadow.size(); ++i) {
        EXPECT_EQ(with.frame.samples[4 * i], without.frame.samples[4 * i]) << "pixel " << i;
        decided += with.frame.samples[4 * i + 1] == 1 || with.frame.samples[4 * i + 1] == 2;
        EXPECT_NE(without.frame.samples[4 * i + 1], 1u);
    }
    EXPECT_GT(decided, with.frame.shadow.size() / 4);
}

// A driver's loop cap ending walks: pixels it reached are unfinished, never wrong.
TEST_F(SoftShadows, WalksTheLoopCapEndsAreUnfinishedNeverWrong) {
    const SceneGeometry scene = test::verification_scene("teapot");
    VerifyRun run;
    run.size = 64;
    run.light = area_lights(test::focus_bounds(scene))[0].second;
    run.emulate_loop_cap = 40;
    const SoftCheckReport r = render_and_check_soft(scene, run);
    EXPECT_GT(r.unfinished, 100u) << describe(r);
    EXPECT_EQ(r.sample_holes + r.sample_acne + r.count_wrong, 0u) << describe(r);
}

// The Monte-Carlo error against an exact 1,024-sample reference (the CPU's exact answer for each
// sample, from the frame's own origins) falls with N and is small at 64.
TEST_F(SoftShadows, VisibilityConvergesToTheExactReference) {
    const SceneGeometry scene = test::verification_scene("teapot");
    VerifyRun run;
    run.size = 48;
    run.light = area_lights(test::focus_bounds(scene))[0].second;
    run.samples = 1;
    const std::vector<uint16_t> reference = exact_soft_visibility(test::render_dump(scene, run), 1024, 0);
    std::vector<double> rmse;
    for (int n : {4, 16, 64}) {
        run.samples = n;
        const FrameDump f = test::render_dump(scene, run);
        ASSERT_TRUE(check_soft_dump(f).passed());
        double sum = 0.0;
        std::size_t count = 0;
        for (std::size_t i = 0; i < f.frame.shadow.size(); ++i) {
            const uint8_t code = f.frame.shadow[i];
            if (f.frame.triangle[i] < 0 || (code != 0 && code != 1 && code != 4)) continue;
            const double truth = reference[i] / 1024.0, ours = f.frame.samples[4 * i] / double(n);
            sum += (truth - ours) * (truth - ours);
            ++count;
        }
        ASSERT_GT(count, 500u);
        rmse.push_back(std::sqrt(sum / count));
    }
    std::cout << fmt::format("[ rmse     ] 4: {:.4f} 16: {:.4f} 64: {:.4f}\n", rmse[0], rmse[1], rmse[2]);
    EXPECT_LT(rmse[1], rmse[0]);
    EXPECT_LT(rmse[2], rmse[1]);
    EXPECT_LT(rmse[2], 0.03);
}

// ---- Broken variants ----

TEST_F(SoftShadows, CatchesSamplesFromAnotherSequence) {
    const SceneGeometry scene = test::verification_scene("teapot");
    VerifyRun run;
    run.size = 80;
    run.light = area_lights(test::focus_bounds(scene))[0].second;
    run.shader_dir = test::shader_dir_with_patch("light_samples.glsl", kBroken + "light_samples_another_scramble.glsl",
                                                 "another_scramble");
    const SoftCheckReport r = render_and_check_soft(scene, run);
    std::cout << "[ broken   ] another sequence: " << describe(r) << "\n";
    EXPECT_GT(r.first_samples_compared, 100u);
    EXPECT_EQ(r.first_sample_mismatches, r.first_samples_compared);
    EXPECT_GT(r.sample_holes + r.sample_acne, 0u);
    EXPECT_FALSE(r.passed());
}

// A square caster over the ground, under a sphere light: its umbra is decided by the beam test
// (one of its triangles covers the beam), the ground around the penumbra too (no caster in the
// beam). A beam test one delta too small claims pixels at the edge of the umbra whose beam the
// square leaves just uncovered: a shell about a thousandth of a unit wide on the ground, so the
// camera looks at a point of that edge from close (0.4 degrees), where the shell is pixels wide,
// and the light's rim is densely probed.
SceneGeometry square_over_ground() {
    SceneGeometry s;
    const float h = 1.0f;
    s.triangles = {{glm::vec3(-h, -h, 2.0f), glm::vec3(h, -h, 2.0f), glm::vec3(h, h, 2.0f)},
                   {glm::vec3(-h, -h, 2.0f), glm::vec3(h, h, 2.0f), glm::vec3(-h, h, 2.0f)},
                   {glm::vec3(-8, -8, 0), glm::vec3(8, -8, 0), glm::vec3(8, 8, 0)},
                   {glm::vec3(-8, -8, 0), glm::vec3(8, 8, 0), glm::vec3(-8, 8, 0)}};
    s.caster = {1, 1, 0, 0};
    return s;
}

TEST_F(SoftShadows, CatchesABeamTestOneDeltaSmall) {
    const SceneGeometry scene = square_over_ground();
    VerifyRun run;
    run.size = 128;
    run.samples = 16;  // the beam pass's scan runs from 16 samples
    run.method = Method::uniform;  // two casters: a two-level grid would be one cell, which takes no beam test
    run.uniform_resolution = 4;
    run.light = Light{false, glm::vec3(0.3f, 0.2f, 6.0f), LightShape::sphere, 0.6f};
    run.soft_check.rim_points = 1024;
    const std::string broken_dir = test::shader_dir_with_patch("beam.glsl", kBroken + "beam_one_delta_small.glsl", "beam_delta");
    // A point on the edge of the umbra the beam test decides.
    std::size_t wrong = 0;
    for (const glm::vec3 at : {glm::vec3(1.03f, -1.236f, 0.0f)}) {
        Camera c;
        c.eye = at + glm::vec3(0.0f, -0.3f, 7.0f);
        c.target = at;
        c.fov_y_degrees = 0.4f;
        run.camera = c;
        run.shader_dir.reset();
        const SoftCheckReport honest = render_and_check_soft(scene, run);
        expect_exact(honest);
        EXPECT_GT(honest.beam_lit + honest.beam_shadowed, 1000u) << describe(honest);
        EXPECT_GT(honest.sampled, 1000u) << describe(honest);
        run.shader_dir = broken_dir;
        const SoftCheckReport broken = render_and_check_soft(scene, run);
        std::cout << "[ broken   ] beam one delta small: " << describe(broken) << "\n";
        wrong += broken.beam_lit_wrong + broken.beam_shadowed_wrong;
    }
    EXPECT_GT(wrong, 0u);
}

// On llvmpipe the brute grid's 16 samples reach the driver's loop cap: the probe marks what it
// may have cut unfinished; without it a walk the cap ended after others passes for finished.
TEST_F(SoftShadows, CatchesALoopCapNoProbeNotices) {
    const SceneGeometry scene = test::verification_scene("teapot");
    VerifyRun run;
    run.method = Method::brute;
    run.size = 200;
    run.light = area_lights(test::focus_bounds(scene))[0].second;
    const SoftCheckReport honest = render_and_check_soft(scene, run);
    std::cout << "[ honest   ] brute, 16 samples: " << describe(honest) << "\n";
    EXPECT_GT(honest.unfinished, 1000u) << describe(honest);
    EXPECT_EQ(honest.sample_holes + honest.sample_acne + honest.count_wrong, 0u) << describe(honest);
    run.shader_dir = test::shader_dir_with_patch("shade.frag", kBroken + "shade_cap_probe_missing.glsl", "no_probe");
    const SoftCheckReport broken = render_and_check_soft(scene, run);
    std::cout << "[ broken   ] no probe: " << describe(broken) << "\n";
    EXPECT_GT(broken.sample_holes + broken.sample_acne + broken.count_wrong, 0u) << describe(broken);
}

}  // namespace
}  // namespace gridshadow
