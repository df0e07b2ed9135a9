// The shadow-mask pass (<gridshadow/shadow_mask.hpp>) on a deferred renderer's G-buffer: with
// triangle ids it is exact and equals the tools' frame; from the depth alone its error is what
// the exact checker counts; loop-capped walks are resumed; the caller's state is left alone.
#include <gtest/gtest.h>

#include <glad/gl.h>

#include <algorithm>
#include <iostream>

#include <glm/gtc/matrix_inverse.hpp>

#include <gridshadow/gridshadow.hpp>
#include <gridshadow/shadow_mask.hpp>

#include "caller_context.hpp"
#include "frame_dump.hpp"
#include "render_inputs.hpp"
#include "scene_textures.hpp"
#include "shadow_check.hpp"
#include "shadow_renderer.hpp"
#include "verification_scenes.hpp"

namespace gridshadow {
namespace {

const std::string kTeapot = std::string(GRIDSHADOW_SOURCE_DIR) + "/meshes/teapot.obj";
const std::string kFiveCubes = std::string(GRIDSHADOW_SOURCE_DIR) + "/meshes/five_cubes.json";
const std::string kStadium = std::string(GRIDSHADOW_SOURCE_DIR) + "/tests/scenes/roof_stadium.json";

class ShadowMaskPass : public test::CallerContext {};

constexpr int kSize = 256;

// The tools' frame of a scene: its G-buffer stands in for a deferred renderer's.
struct Deferred {
    PreparedScene scene;
    std::unique_ptr<ShadowRenderer> tools;
    FrameImages frame;
    glm::mat4 world_from_clip{1.0f};
};

Deferred deferred(const std::string& input) {
    GridRequest r;
    r.method = Method::twolevel;
    Deferred d{prepare_scene(input, r), nullptr, {}, glm::mat4(1.0f)};
    RenderSettings s;
    s.width = s.height = kSize;
    s.camera = frame_camera(d.scene.grid.caster_bounds(), 1.0f);
    s.light = default_light(d.scene.grid.caster_bounds());
    d.tools = std::make_unique<ShadowRenderer>(d.scene.gs(), query_texture_limits(), s);
    (void)d.tools->render(true);
    d.frame = d.tools->read_back(true);
    Bounds all{glm::vec3(INFINITY), glm::vec3(-INFINITY)};
    for (const Triangle& t : d.scene.gs().scene.triangles)
        for (const glm::vec3& v : t) all = {glm::min(all.lo, v), glm::max(all.hi, v)};
    d.world_from_clip = glm::inverse(s.camera.clip_from_world(1.0f, view_radius(s.camera, all)));
    return d;
}

// A mask frame judged by the exact checker, with the true ids where the pass had none.
CheckReport judge(const Deferred& d, const ExternalFrame& e, FrameImages* out = nullptr, int emulate_cap = 0,
                  std::optional<std::string> shader_dir = {}) {
    RenderSettings s = d.tools->settings();
    s.walk.emulate_loop_cap = emulate_cap;
    s.shader_dir = shader_dir;
    RenderHooks hooks;
    hooks.external = e;
    ShadowRenderer mask(d.scene.gs(), query_texture_limits(), s, &hooks);
    (void)mask.render(true);
    FrameImages f = mask.read_back(true);
    if (e.triangle_texture == 0) f.triangle = d.frame.triangle;
    if (out) *out = f;
    FrameDump dump{f, d.scene.gs().scene, s.light, view_rays(e.world_from_clip, kSize, kSize).eye, "twolevel", 0};
    return check_dump(dump);
}

std::vector<uint8_t> read_r8(GLuint texture) {
    std::vector<uint8_t> px(static_cast<std::size_t>(kSize) * kSize);
    glBindTexture(GL_TEXTURE_2D, texture);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glGetTexImage(GL_TEXTURE_2D, 0, GL_RED, GL_UNSIGNED_BYTE, px.data());
    return px;  // row 0 = bottom
}

// With ids: exact (0 holes, 0 acne, 0 walk errors) on three scenes, and the public pass's mask is
// that frame's answers exactly; given the Camera's rays, the tools' frame's.
TEST_F(ShadowMaskPass, WithTriangleIdsIsExactAndTheToolsFrame) {
    for (const std::string& input : {kTeapot, kFiveCubes, kStadium}) {
        SCOPED_TRACE(input);
        const Deferred d = deferred(input);
        FrameImages external;
        const CheckReport r = judge(d, {d.world_from_clip, d.tools->triangle_texture(), 0, 0, 0.0f, {}}, &external);
        std::cout << "[ mask ids ] " << input.substr(input.rfind('/') + 1) << ": " << r.traced << " traced, " << r.holes
                  << " holes, " << r.acne << " acne, " << r.ambiguous << " ambiguous, " << r.walk_holes + r.walk_acne
                  << " walk errors, farthest origin " << r.origin_distance_max_ulps << " ulps of S\n";
        EXPECT_TRUE(r.passed());
        EXPECT_GT(r.traced, 5000u);

        // The public pass writes that frame's answers into the caller's R8 texture, bit for bit.
        ShadowMask pass(d.scene.grid, loader());
        GLuint mask = 0;
        glGenTextures(1, &mask);
        glBindTexture(GL_TEXTURE_2D, mask);
        glTexStorage2D(GL_TEXTURE_2D, 1, GL_R8, kSize, kSize);
        MaskInputs in;
        in.width = in.height = kSize;
        in.world_from_clip = d.world_from_clip;
        in.triangle_texture = d.tools->triangle_texture();
        pass.render(in, d.tools->settings().light, mask);
        const std::vector<uint8_t> got = read_r8(mask);
        std::size_t differ = 0, from_tools = 0, dark = 0;
        auto expected = [](uint8_t code) { return code == 0 || code == 255 ? 255 : 0; };
        for (int y = 0; y < kSize; ++y)
            for (int x = 0; x < kSize; ++x) {
                const std::size_t top = static_cast<std::size_t>(kSize - 1 - y) * kSize + x;
                const uint8_t m = got[static_cast<std::size_t>(y) * kSize + x];
                differ += m != expected(external.shadow[top]);
                from_tools += m != expected(d.frame.shadow[top]);
                dark += m == 0;
            }
        // Against the tools' own frame only the view rays differ (from the matrix, not the
        // Camera): answers flip where a shadow boundary passes between the two points.
        std::cout << "[ mask ids ] public pass: " << differ << " of " << kSize * kSize << " differ from its frame, "
                  << from_tools << " from the tools' (view rays rounded differently), " << dark << " shadowed\n";
        EXPECT_EQ(differ, 0u);
        EXPECT_LT(from_tools, static_cast<std::size_t>(kSize * kSize / 1000));
        EXPECT_GT(dark, 200u);
        // Given the Camera's own rays, the mask is the tools' frame bit for bit.
        const Camera& camera = d.tools->settings().camera;
        in.rays = ViewRays{camera.eye, camera.pixel_rays(kSize, kSize)};
        pass.render(in, d.tools->settings().light, mask);
        const std::vector<uint8_t> same = read_r8(mask);
        std::size_t differ_camera = 0;
        for (int y = 0; y < kSize; ++y)
            for (int x = 0; x < kSize; ++x)
                differ_camera += same[static_cast<std::size_t>(y) * kSize + x] !=
                                 expected(d.frame.shadow[static_cast<std::size_t>(kSize - 1 - y) * kSize + x]);
        EXPECT_EQ(differ_camera, 0u);
        glDeleteTextures(1, &mask);
    }
}

// From the depth alone (a float depth buffer, no ids, no normals): the point is reconstructed and
// moved towards the eye by the depth's error bound, so it lies off the surface by up to that
// much: a shadow boundary within that reach of a pixel's point can be missed (holes, and acne at
// concave creases). The exact checker counts what that costs; it stays under 0.25 % of the traced
// pixels, own-triangle hits included (the walk errors: no id is excluded). Without the bound (the
// broken variant) points fall behind their own surface: several times the acne.
TEST_F(ShadowMaskPass, FromDepthAloneHasTheErrorTheCheckerCounts) {
    const std::string no_reach =
        test::shader_dir_with_patch("shade.frag", std::string(GRIDSHADOW_SOURCE_DIR) + "/tests/broken/mask_depth_no_reach.glsl",
                                    "mask_depth_no_reach");
    for (const std::string& input : {kTeapot, kFiveCubes, kStadium}) {
        SCOPED_TRACE(input);
        const Deferred d = deferred(input);
        const ExternalFrame depth{d.world_from_clip, 0, d.tools->depth_texture(), 0, 0.0f, {}};
        const CheckReport r = judge(d, depth);
        const std::size_t self = r.walk_holes + r.walk_acne;
        std::cout << "[ mask z   ] " << input.substr(input.rfind('/') + 1) << ": " << r.traced << " traced, " << r.holes
                  << " holes, " << r.acne << " acne, " << self << " own-triangle hits, " << r.ambiguous << " ambiguous\n";
        EXPECT_LE(static_cast<double>(r.holes + r.acne + self), 0.0025 * static_cast<double>(r.traced));
        EXPECT_GT(r.traced, 5000u);
        const CheckReport broken = judge(d, depth, nullptr, 0, no_reach);
        std::cout << "[ broken   ] without the depth's error bound: " << broken.acne << " acne\n";
        if (r.traced > 20000) {
            EXPECT_GT(broken.acne, 5 * (r.acne + self) + 100);
        }
    }
}

// From the depth with the caller's geometric normals: the facing rule comes back (pixels facing
// away are shadowed by rule, as in the tools' frame), the errors stay within the same bound.
TEST_F(ShadowMaskPass, FromDepthWithNormalsKeepsTheFacingRule) {
    const Deferred d = deferred(kTeapot);
    // The caller's normal buffer: each pixel's face normal, rows bottom-up as GL stores them.
    std::vector<float> normals(static_cast<std::size_t>(kSize) * kSize * 4, 0.0f);
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            const int t = d.frame.triangle[static_cast<std::size_t>(y) * kSize + x];
            if (t < 0) continue;
            const Triangle& tri = d.scene.gs().scene.triangles[static_cast<std::size_t>(t)];
            const glm::vec3 n = glm::normalize(glm::cross(tri[1] - tri[0], tri[2] - tri[0]));
            const std::size_t at = (static_cast<std::size_t>(kSize - 1 - y) * kSize + x) * 4;
            normals[at] = n.x;
            normals[at + 1] = n.y;
            normals[at + 2] = n.z;
        }
    GLuint normal_texture = 0;
    glGenTextures(1, &normal_texture);
    glBindTexture(GL_TEXTURE_2D, normal_texture);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, kSize, kSize);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, kSize, kSize, GL_RGBA, GL_FLOAT, normals.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    FrameImages with, without;
    const CheckReport r = judge(d, {d.world_from_clip, 0, d.tools->depth_texture(), normal_texture, 0.0f, {}}, &with);
    (void)judge(d, {d.world_from_clip, 0, d.tools->depth_texture(), 0, 0.0f, {}}, &without);
    const auto facing = [](const FrameImages& f) { return std::count(f.shadow.begin(), f.shadow.end(), uint8_t{2}); };
    std::cout << "[ mask z+n ] teapot: " << r.traced << " traced, " << r.holes << " holes, " << r.acne << " acne, "
              << facing(with) << " facing away (the tools' frame: " << facing(d.frame) << ", without normals: "
              << facing(without) << ")\n";
    EXPECT_EQ(facing(without), 0);
    EXPECT_GT(facing(with), facing(d.frame) * 9 / 10);
    EXPECT_LE(static_cast<double>(r.holes + r.acne + r.facing_wrong), 0.0025 * static_cast<double>(r.traced));
    glDeleteTextures(1, &normal_texture);
}

// Walks cut by an emulated loop cap are resumed in the mask pass as in the tools' frame.
TEST_F(ShadowMaskPass, ResumesCutWalks) {
    const Deferred d = deferred(kTeapot);
    FrameImages capped, plain;
    (void)judge(d, {d.world_from_clip, d.tools->triangle_texture(), 0, 0, 0.0f, {}}, &plain);
    const CheckReport r = judge(d, {d.world_from_clip, d.tools->triangle_texture(), 0, 0, 0.0f, {}}, &capped, 5);
    EXPECT_TRUE(r.passed());
    EXPECT_EQ(capped.shadow, plain.shadow);
}

// Inputs that are not what MaskInputs promises get one line naming the field: a wrong size, a
// wrong format, something that is not a texture.
TEST_F(ShadowMaskPass, BadInputsAreOneLineErrors) {
    const Deferred d = deferred(kFiveCubes);
    ShadowMask pass(d.scene.grid, loader());
    GLuint small = 0, rgba = 0, mask = 0;
    glGenTextures(1, &small);
    glBindTexture(GL_TEXTURE_2D, small);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_R8, kSize / 2, kSize);
    glGenTextures(1, &rgba);
    glBindTexture(GL_TEXTURE_2D, rgba);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, kSize, kSize);
    glGenTextures(1, &mask);
    glBindTexture(GL_TEXTURE_2D, mask);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_R8, kSize, kSize);
    auto message = [&](MaskInputs in, GLuint target) {
        in.width = in.height = kSize;
        in.world_from_clip = d.world_from_clip;
        try {
            pass.render(in, d.tools->settings().light, target);
        } catch (const std::runtime_error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    MaskInputs ids;
    ids.triangle_texture = d.tools->triangle_texture();
    MaskInputs wrong_ids;
    wrong_ids.triangle_texture = rgba;
    MaskInputs not_a_texture;
    not_a_texture.triangle_texture = 987654;
    EXPECT_EQ(message(ids, mask), "");
    EXPECT_EQ(message(ids, small), "gridshadow: the mask texture is 128x256, the frame 256x256");
    EXPECT_EQ(message(ids, rgba), "gridshadow: the mask texture has internal format 0x8058, not one the mask pass reads");
    EXPECT_EQ(message(wrong_ids, mask),
              "gridshadow: MaskInputs::triangle_texture has internal format 0x8058, not one the mask pass reads");
    EXPECT_EQ(message(not_a_texture, mask), "gridshadow: MaskInputs::triangle_texture 987654 is not a texture");
    EXPECT_EQ(message(MaskInputs{}, mask), "gridshadow: MaskInputs needs a triangle id texture or a depth texture");
    // An area light is the renderer's (it samples in passes of its own): refused, not drawn as its centre.
    const Light sphere{false, glm::vec3(0.0f, 0.0f, 9.0f), LightShape::sphere, 0.5f};
    ids.width = ids.height = kSize;
    ids.world_from_clip = d.world_from_clip;
    try {
        pass.render(ids, sphere, mask);
        ADD_FAILURE() << "an area light was drawn";
    } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()),
                  "gridshadow: a sphere light's soft shadows are ShadowRenderer's; the mask pass takes a point or directional light");
    }
    glDeleteTextures(1, &small);
    glDeleteTextures(1, &rgba);
    glDeleteTextures(1, &mask);
}

// The caller's state survives a mask frame: the bindings and enables render() promises to restore.
TEST_F(ShadowMaskPass, LeavesTheCallersStateAlone) {
    const Deferred d = deferred(kFiveCubes);
    ShadowMask pass(d.scene.grid, loader());
    GLuint mask = 0, mine[2], fbo = 0, vao = 0;
    glGenTextures(1, &mask);
    glBindTexture(GL_TEXTURE_2D, mask);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_R8, kSize, kSize);
    glGenTextures(2, mine);
    glGenFramebuffers(1, &fbo);
    glGenVertexArrays(1, &vao);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glBindVertexArray(vao);
    glViewport(3, 4, 50, 60);
    glEnable(GL_BLEND);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_GEQUAL);
    glStencilFunc(GL_NOTEQUAL, 3, 0x0F);
    glStencilMask(0x3C);
    GLuint image = 0;
    glGenTextures(1, &image);
    glBindTexture(GL_TEXTURE_2D, image);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32UI, 4, 4);
    glBindImageTexture(0, image, 0, GL_FALSE, 0, GL_READ_ONLY, GL_RGBA32UI);
    glActiveTexture(GL_TEXTURE5);
    glBindTexture(GL_TEXTURE_2D, mine[0]);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, mine[1]);
    glActiveTexture(GL_TEXTURE2);
    auto get = [](GLenum e) {
        GLint v[4] = {};
        glGetIntegerv(e, v);
        return std::vector<GLint>(v, v + (e == GL_VIEWPORT ? 4 : 1));
    };
    const std::vector<GLenum> state = {GL_DRAW_FRAMEBUFFER_BINDING, GL_VERTEX_ARRAY_BINDING, GL_VIEWPORT, GL_ACTIVE_TEXTURE,
                                       GL_DEPTH_FUNC, GL_STENCIL_FUNC, GL_STENCIL_REF, GL_STENCIL_VALUE_MASK,
                                       GL_STENCIL_WRITEMASK};
    std::vector<std::vector<GLint>> before;
    for (GLenum e : state) before.push_back(get(e));
    MaskInputs in;
    in.width = in.height = kSize;
    in.world_from_clip = d.world_from_clip;
    in.triangle_texture = d.tools->triangle_texture();
    pass.render(in, d.tools->settings().light, mask);
    for (std::size_t i = 0; i < state.size(); ++i) EXPECT_EQ(get(state[i]), before[i]) << "state " << i;
    EXPECT_TRUE(glIsEnabled(GL_BLEND));
    GLint image_bound = 0;
    glGetIntegeri_v(GL_IMAGE_BINDING_NAME, 0, &image_bound);
    EXPECT_EQ(image_bound, static_cast<GLint>(image));
    EXPECT_TRUE(glIsEnabled(GL_DEPTH_TEST));
    glActiveTexture(GL_TEXTURE5);
    EXPECT_EQ(get(GL_TEXTURE_BINDING_2D)[0], static_cast<GLint>(mine[0]));
    glActiveTexture(GL_TEXTURE0);
    EXPECT_EQ(get(GL_TEXTURE_BINDING_2D)[0], static_cast<GLint>(mine[1]));
    glDisable(GL_BLEND);
    glDepthFunc(GL_LESS);
    glStencilFunc(GL_ALWAYS, 0, 0xFF);
    glStencilMask(0xFF);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glBindVertexArray(0);
    glDeleteFramebuffers(1, &fbo);
    glDeleteVertexArrays(1, &vao);
    glDeleteTextures(2, mine);
    glDeleteTextures(1, &mask);
    glBindImageTexture(0, 0, 0, GL_FALSE, 0, GL_READ_ONLY, GL_R8);
    glDeleteTextures(1, &image);
}

}  // namespace
}  // namespace gridshadow
