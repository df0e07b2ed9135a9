// A caller's forward pass: its own program draws its own triangles, and each fragment shades the
// position the rasterizer interpolated (the path most forward renderers take) with the include's
// gs_project_to_plane and gs_shadow_ray, the steps gs_shadow is made of. Its frame is judged by
// gridshadow-check's exact judge (check_dump) at the documented band, 8 ulps of the scene's
// largest coordinate, from the origin to 10^6: no hole, no acne, every origin on the visible
// side and inside the band. An offset smaller than the point's own error is caught.
#include <gtest/gtest.h>

#include <glad/gl.h>

#include <cmath>
#include <iostream>

#include <fmt/format.h>
#include <glm/gtc/type_ptr.hpp>

#include <gridshadow/gridshadow.hpp>

#include "caller_context.hpp"
#include "framebuffer.hpp"
#include "shader_program.hpp"
#include "scene_textures.hpp"
#include "surface_point.hpp"
#include "triangle_plane.hpp"
#include "verification_scenes.hpp"

namespace gridshadow {
namespace {

// The rock (a scanned object's small triangles and creases) on its ground, a box beside it, a
// plate floating over the ground and 400 small tilted triangles above it all: in base units, then
// scaled by 100 and moved by `offset`, in double, rounded once.
SceneGeometry forward_scene(double offset) {
    SceneGeometry base = test::verification_scene("rock");
    const Triangle ground0 = base.triangles[base.triangles.size() - 2], ground1 = base.triangles.back();
    base.triangles.resize(base.triangles.size() - 2);
    auto quad = [&](glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {
        base.triangles.push_back({a, b, c});
        base.triangles.push_back({a, c, d});
    };
    auto box = [&](glm::vec3 lo, glm::vec3 hi) {
        const glm::vec3 p[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                                {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
        quad(p[0], p[3], p[2], p[1]);
        quad(p[4], p[5], p[6], p[7]);
        quad(p[0], p[1], p[5], p[4]);
        quad(p[1], p[2], p[6], p[5]);
        quad(p[2], p[3], p[7], p[6]);
        quad(p[3], p[0], p[4], p[7]);
    };
    box({1.4f, -0.5f, 0.0f}, {2.3f, 0.4f, 0.9f});
    box({-2.6f, -1.2f, 1.3f}, {-1.3f, 1.0f, 1.36f});
    for (int i = 0; i < 400; ++i) {
        const float x = -2.0f + 0.2f * static_cast<float>(i % 20), y = -2.0f + 0.2f * static_cast<float>(i / 20);
        const float a = 0.37f * static_cast<float>(i), z = 2.5f + 0.1f * std::sin(0.9f * a);
        const glm::vec3 c(x, y, z);
        base.triangles.push_back({c, c + glm::vec3(0.06f * std::cos(a), 0.06f * std::sin(a), 0.02f),
                                  c + glm::vec3(-0.03f * std::sin(a), 0.05f * std::cos(a), 0.04f)});
    }
    base.triangles.push_back(ground0);
    base.triangles.push_back(ground1);
    base.caster.assign(base.triangles.size(), 1);
    base.caster[base.triangles.size() - 2] = base.caster.back() = 0;  // the ground receives
    return test::transformed(base, glm::dvec3(offset, 0.5 * offset, 0.0), 100.0, 0.0);
}

const char* kVertex = R"(#version 450 core
layout(location = 0) in vec3 a_position;
uniform vec3 u_origin;          // camera-relative clip coordinates, as a renderer far from 0 does
uniform mat4 u_clip_from_rel;
out vec3 v_world;
void main() {
    v_world = a_position;
    gl_Position = u_clip_from_rel * vec4(a_position - u_origin, 1.0);
}
)";

// The steps gs_shadow takes, kept for the judge, and gs_shadow itself beside them.
const char* kFragment = R"(
uniform vec3 u_eye, u_light;
in vec3 v_world;
layout(location = 0) out int o_id;
layout(location = 1) out vec4 o_position;
layout(location = 2) out vec4 o_ray;
layout(location = 3) out uvec2 o_code;  // (0 lit, 1 shadowed, 2 facing away, 3 cut; gs_shadow's, the same)
layout(location = 4) out vec4 o_interpolated;
void main() {
    int id = gl_PrimitiveID;
    vec3 side = u_eye - v_world;
    vec3 q = gs_project_to_plane(v_world, id);
    GsShadowRay r = gs_shadow_ray(q, id, side, u_light, false);
    uint code = 2u;
    if (r.cos_theta > 0.0) {
        int o = gs_occlusion(r.origin, r.dir, r.t_max, id);
        code = o == 0 ? 0u : (o > 0 ? 1u : 3u);
    }
    float lit = gs_shadow(v_world, side, id, u_light, false);
    uint library = lit == 1.0 ? 0u : (lit == 0.0 ? (code == 2u ? 2u : 1u) : 3u);
    o_id = id;
    o_position = vec4(q, 1.0);
    o_ray = code == 2u ? vec4(intBitsToFloat(0x7fc00000)) : vec4(r.origin, r.t_max);
    o_code = uvec2(code, library);
    o_interpolated = vec4(v_world, 1.0);
}
)";

struct ForwardFrame {
    FrameDump dump;
    std::size_t library_differs = 0;  // pixels where gs_shadow answers otherwise than its steps
    /// Traced pixels whose projected point or origin the CPU mirror (surface_point.hpp) does not
    /// give bit for bit from the interpolated position, and how many were compared.
    std::size_t mirror_differs = 0, mirror_compared = 0;
};

// Draws `scene` with the caller's program (the include's text edited by `edit`, if any) at
// size x size pixels and reads the frame back as a dump for the judge.
ForwardFrame draw_forward(const SceneGeometry& scene, const GetProcAddress& loader, int size,
                          const std::pair<std::string, std::string>& edit = {}) {
    std::vector<float> positions;
    std::vector<uint32_t> indices;
    for (const Triangle& t : scene.triangles)
        for (const glm::vec3& v : t) {
            indices.push_back(static_cast<uint32_t>(positions.size() / 3));
            positions.insert(positions.end(), {v.x, v.y, v.z});
        }
    const ShadowGrid grid = build_shadow_grid({positions, indices, scene.caster});
    const GpuGrid gpu(grid, loader, {.first_texture_unit = 2});
    std::string include = gpu.glsl();
    if (!edit.first.empty()) {
        const std::size_t at = include.find(edit.first);
        if (at == std::string::npos) throw std::runtime_error("the include has no line " + edit.first);
        include.replace(at, edit.first.size(), edit.second);
    }
    const ShaderProgram program(ProgramSources{"forward", {{"forward.vert", kVertex}},
                                               {{"forward.frag", "#version 450 core\n" + include + kFragment}}, {}, ""});
    // The view: the rock from the side and above, the light above and aside, both in base units.
    const Bounds b = test::focus_bounds(scene);
    const glm::vec3 c = b.center(), ext = b.hi - b.lo;
    const float r = 0.5f * glm::length(ext);
    Camera camera;
    camera.target = c;
    camera.eye = c + glm::vec3(0.9f * r, -1.9f * r, 1.1f * r);
    const glm::vec3 light = c + glm::vec3(-0.8f * r, -0.5f * r, 2.6f * r);
    Camera relative = camera;
    relative.eye -= c;
    relative.target -= c;
    const glm::mat4 clip = relative.clip_from_world(1.0f, 3.0f * r);

    GLuint vao = 0, vbo = 0;
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(1, &vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(positions.size() * 4), positions.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 12, nullptr);
    glEnableVertexAttribArray(0);
    Framebuffer target(size, size, {GL_R32I, GL_RGBA32F, GL_RGBA32F, GL_RG32UI, GL_RGBA32F});
    target.clear();
    target.clear_color(0, glm::ivec4(-1));
    glEnable(GL_DEPTH_TEST);
    glUseProgram(program.id());
    gpu.bind(program.id());
    program.set("u_origin", c);
    glUniformMatrix4fv(glGetUniformLocation(program.id(), "u_clip_from_rel"), 1, GL_FALSE, glm::value_ptr(clip));
    program.set("u_eye", camera.eye);
    program.set("u_light", light);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(indices.size()));
    glDisable(GL_DEPTH_TEST);

    ForwardFrame out;
    FrameImages& f = out.dump.frame;
    f.width = f.height = size;
    f.triangle = target.read_color<int32_t>(0);
    const std::vector<float> pos4 = target.read_color<float>(1);
    f.ray = target.read_color<float>(2);
    const std::vector<uint32_t> codes = target.read_color<uint32_t>(3);
    const std::vector<float> interpolated = target.read_color<float>(4);
    const std::size_t n = f.triangle.size();
    f.shadow.assign(n, 255);
    f.position.assign(3 * n, NAN);
    for (std::size_t i = 0; i < n; ++i) {
        if (f.triangle[i] < 0) continue;
        f.shadow[i] = static_cast<uint8_t>(codes[2 * i]);
        out.library_differs += codes[2 * i] != codes[2 * i + 1];
        for (int k = 0; k < 3; ++k) f.position[3 * i + k] = pos4[4 * i + k];
        if (codes[2 * i] == 2u) continue;
        // The mirror: the same float operations from the interpolated position.
        const Triangle& tri = grid.data().scene.triangles[static_cast<std::size_t>(f.triangle[i])];
        const glm::vec4 plane = triangle_plane(tri), anchor = triangle_anchor(tri);
        const glm::vec3 p(interpolated[4 * i], interpolated[4 * i + 1], interpolated[4 * i + 2]);
        const glm::vec3 q = project_to_plane(p, plane, anchor), side = camera.eye - p;
        const glm::vec3 n(plane);
        const glm::vec3 o = offset_ray_origin(q, glm::dot(n, side) < 0.0f ? -n : n, plane_tilt(q, anchor));
        ++out.mirror_compared;
        out.mirror_differs += q != glm::vec3(pos4[4 * i], pos4[4 * i + 1], pos4[4 * i + 2]) ||
                              o != glm::vec3(f.ray[4 * i], f.ray[4 * i + 1], f.ray[4 * i + 2]);
    }
    glDeleteBuffers(1, &vbo);
    glDeleteVertexArrays(1, &vao);
    out.dump.scene = grid.data().scene;
    out.dump.light = Light{false, light};
    out.dump.eye = camera.eye;
    out.dump.method = "twolevel";
    return out;
}

class ForwardPass : public test::CallerContext {};

TEST_F(ForwardPass, InterpolatedPositionsAreExactAtTheBandFromTheOriginToAMillion) {
    for (double offset : {0.0, 1e3, 3e4, 1e5, 1e6}) {
        SCOPED_TRACE(fmt::format("offset {}", offset));
        const ForwardFrame frame = draw_forward(forward_scene(offset), loader(), 256);
        const CheckReport r = check_dump(frame.dump);
        double smallest = 0.0;  // the narrowest band the same frame holds (reported, not judged)
        for (double band : {2.0, 3.0, 4.0, 6.0, 8.0}) {
            CheckOptions o;
            o.surface_ulps = band;
            if (check_dump(frame.dump, o).passed()) {
                smallest = band;
                break;
            }
        }
        std::cout << fmt::format("[          ] offset {:g}: traced {}, shadowed {}, ambiguous {}, holes {}, acne {}, "
                                 "farthest origin {:.2f} ulps of S, beyond the band {}, wrong side {}; exact from a "
                                 "band of {:g} ulps\n",
                                 offset, r.traced, r.reference_shadowed, r.ambiguous, r.holes, r.acne,
                                 r.origin_distance_max_ulps, r.origin_beyond_band, r.origin_wrong_side, smallest);
        EXPECT_TRUE(r.passed());
        EXPECT_GT(r.traced, 20000u);
        EXPECT_GT(r.reference_shadowed, 4000u);
        EXPECT_EQ(r.walk_holes + r.walk_acne, 0u);
        EXPECT_LE(r.origin_distance_max_ulps, 8.0);
        // At 10^6 the small triangles are some 80 ulps of S across: the band holds a share of
        // their shadows' edges (2.3 %, against 0.3 % at 10^5).
        EXPECT_LE(static_cast<double>(r.ambiguous), 0.05 * static_cast<double>(r.traced));
        EXPECT_EQ(frame.library_differs, 0u) << "gs_shadow answers as its steps";
        // On a driver whose + - * / sqrt are IEEE (llvmpipe) the shader's point and origin are the
        // mirror's bit for bit; elsewhere only the judge above holds them.
        EXPECT_GT(frame.mirror_compared, 20000u);
        if (query_texture_limits().ieee_arithmetic) {
            EXPECT_EQ(frame.mirror_differs, 0u);
        }
    }
}

// Half an ulp of the point's magnitude and no tilt: less than the projected point's own error
// (its coordinates' rounding alone is up to 0.87 ulp across the plane). Origins fall behind
// their triangles, which the judge counts as errors.
TEST_F(ForwardPass, CatchesAnOffsetSmallerThanThePointsError) {
    const ForwardFrame frame = draw_forward(forward_scene(1e5), loader(), 256,
                                            {"precise float s = GS_OFFSET_ULPS * gs_ulp(m) + tilt;",
                                             "precise float s = 0.5 * gs_ulp(m);"});
    const CheckReport r = check_dump(frame.dump);
    std::cout << fmt::format("[ broken   ] half an ulp: {} origins behind their triangle, {} holes, {} acne\n",
                             r.origin_wrong_side, r.holes, r.acne);
    EXPECT_FALSE(r.passed());
    EXPECT_GT(r.origin_wrong_side, 0u);
    // The mirror comparison bites too: the shader's origins are no longer the mirror's.
    if (query_texture_limits().ieee_arithmetic) {
        EXPECT_GT(frame.mirror_differs, frame.mirror_compared / 2);
    }
}

}  // namespace
}  // namespace gridshadow
