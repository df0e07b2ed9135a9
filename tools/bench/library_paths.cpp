#include "library_paths.hpp"

#include <glad/gl.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include <gridshadow/shadow_grid.hpp>
#include <gridshadow/shadow_mask.hpp>

#include "framebuffer.hpp"
#include "gl_check.hpp"
#include "scene_textures.hpp"
#include "frame_dump.hpp"
#include "shader_program.hpp"
#include "shadow_check.hpp"

namespace gridshadow {

namespace {

// What a caller's renderer draws: every triangle with three vertices of its own, so
// gl_PrimitiveID is the grid's id (one draw over the whole buffer).
// invariant: the depth pass and the shading pass at equal depth must compute the same depth.
const char* kVertex = R"(#version 450 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_clip_from_world;
invariant gl_Position;
void main() { gl_Position = u_clip_from_world * vec4(a_position, 1.0); }
)";

const char* kDepthOnly = "#version 450 core\nvoid main() {}\n";

const char* kIds = "#version 450 core\nout int o_id;\nvoid main() { o_id = gl_PrimitiveID; }\n";

// After the include: the caller's shading, with the shadow of the tools' visible point.
const char* kEmbed = R"(
uniform vec3 u_eye, u_ray_corner, u_ray_dx, u_ray_dy;
uniform vec4 u_light;
layout(location = 0) out vec4 o_color;
layout(location = 1) out uint o_lit;
void main() {
    int id = gl_PrimitiveID;
    precise vec3 d = u_ray_corner + gl_FragCoord.x * u_ray_dx + gl_FragCoord.y * u_ray_dy;
    vec3 p = gs_view_ray_point(u_eye, d, id);
    float lit = gs_shadow(p, u_eye - p, id, u_light.xyz, u_light.w == 0.0);
    o_color = vec4(vec3(0.18 + 0.82 * lit), 1.0);
    o_lit = lit == 0.5 ? 2u : uint(lit);  // 2: a walk the loop cap cut (unknown)
}
)";

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

nlohmann::json library_paths(const ShadowGrid& grid, const RenderSettings& settings, int frames,
                             const GetProcAddress& get_proc_address) {
    const int w = settings.width, h = settings.height;
    const GridScene& gs = grid.data();
    ShadowRenderer tools(grid, {}, settings);
    // Should the include refuse the grid (texture units), only the mask pass is timed.
    std::optional<GpuGrid> gpu;
    std::string refused;
    try {
        gpu.emplace(grid, get_proc_address);
    } catch (const std::runtime_error& e) {
        refused = e.what();
    }
    ShadowMask mask(grid, get_proc_address);

    std::vector<float> vertices;
    vertices.reserve(gs.scene.triangles.size() * 9);
    Bounds all{glm::vec3(INFINITY), glm::vec3(-INFINITY)};
    for (const Triangle& t : gs.scene.triangles)
        for (const glm::vec3& v : t) {
            vertices.insert(vertices.end(), {v.x, v.y, v.z});
            all = {glm::min(all.lo, v), glm::max(all.hi, v)};
        }
    GLuint vao = 0, vbo = 0;
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(1, &vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * 4), vertices.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(0);
    const auto count = static_cast<GLsizei>(gs.scene.triangles.size() * 3);

    const float aspect = static_cast<float>(w) / static_cast<float>(h);
    const glm::mat4 clip = settings.camera.clip_from_world(aspect, view_radius(settings.camera, all));
    const PixelRays rays = settings.camera.pixel_rays(w, h);
    auto vs = [] { return std::vector<ShaderSource>{{"caller.vert", kVertex}}; };
    ShaderProgram depth_only(ProgramSources{"caller depth", vs(), {{"caller_depth.frag", kDepthOnly}}, {}, ""});
    ShaderProgram ids(ProgramSources{"caller ids", vs(), {{"caller_ids.frag", kIds}}, {}, ""});
    ShaderProgram embed;
    if (gpu) embed = ShaderProgram(ProgramSources{"caller embed", vs(), {{"caller_embed.frag", "#version 450 core\n" + gpu->glsl() + kEmbed}}, {}, ""});
    Framebuffer forward(w, h, {GL_RGBA8, GL_R8UI}, true), gbuffer(w, h, {GL_R32I}, true);
    GLuint mask_texture = 0;
    glGenTextures(1, &mask_texture);
    glBindTexture(GL_TEXTURE_2D, mask_texture);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_R8, w, h);

    MaskInputs in;
    in.width = w;
    in.height = h;
    in.world_from_clip = glm::inverse(clip);
    in.rays = ViewRays{settings.camera.eye, rays};
    in.triangle_texture = gbuffer.color_texture(0);
    const glm::vec4 light(settings.light.value, settings.light.directional ? 0.0f : 1.0f);

    // Wall clock around each path, the GPU finished before and after: the mask pass times its own
    // passes with a timer query, and GL queries of one kind cannot nest.
    auto timed = [](auto&& work) {
        glFinish();
        const auto t0 = std::chrono::steady_clock::now();
        work();
        glFinish();
        return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    };
    // The embed path's first draw, depth only: the shading draw then runs gs_shadow once per pixel,
    // not once per layer. Timed alone too: the geometry's cost, which the forward path pays twice.
    auto draw_depth = [&] {
        forward.bind();
        forward.clear_color(0, glm::vec4(0.0f));
        forward.clear_color(1, glm::uvec4(1u));
        forward.clear_depth(1.0f);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glBindVertexArray(vao);
        glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
        depth_only.use();
        depth_only.set("u_clip_from_world", clip);
        glDrawArrays(GL_TRIANGLES, 0, count);
        glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    };
    auto draw_embed = [&] {
        draw_depth();
        glDepthFunc(GL_EQUAL);
        glDepthMask(GL_FALSE);
        embed.use();
        gpu->bind(embed.id());
        embed.set("u_clip_from_world", clip);
        embed.set("u_eye", settings.camera.eye);
        embed.set("u_ray_corner", rays.corner);
        embed.set("u_ray_dx", rays.dx);
        embed.set("u_ray_dy", rays.dy);
        embed.set("u_light", light);
        glDrawArrays(GL_TRIANGLES, 0, count);
        glDepthMask(GL_TRUE);
        glDepthFunc(GL_LESS);
    };
    auto draw_mask = [&] {
        gbuffer.bind();
        gbuffer.clear_color(0, glm::ivec4(-1));
        gbuffer.clear_depth(1.0f);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glBindVertexArray(vao);
        ids.use();
        ids.set("u_clip_from_world", clip);
        glDrawArrays(GL_TRIANGLES, 0, count);
        mask.render(in, settings.light, mask_texture);
    };
    auto draw_tools = [&] { (void)tools.render(); };
    (void)timed(draw_tools);
    if (gpu) (void)timed(draw_embed);
    (void)timed(draw_mask);
    std::vector<double> ms_tools, ms_embed, ms_mask, ms_depth;
    for (int i = 0; i < frames; ++i) {
        ms_tools.push_back(timed(draw_tools));
        ms_depth.push_back(timed(draw_depth));  // before the embed frame, whose answers are read back
        if (gpu) ms_embed.push_back(timed(draw_embed));
        ms_mask.push_back(timed(draw_mask));
    }
    // The same shadows: lit (code 0, or no geometry) or not, pixel for pixel.
    const std::vector<uint8_t> codes = tools.read_back(false).shadow;  // row 0 = top
    const std::vector<uint8_t> lit = forward.read_color<uint8_t>(1);
    std::vector<uint8_t> masked(codes.size());
    glBindTexture(GL_TEXTURE_2D, mask_texture);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glGetTexImage(GL_TEXTURE_2D, 0, GL_RED, GL_UNSIGNED_BYTE, masked.data());  // row 0 = bottom
    std::size_t embed_differ = 0, mask_differ = 0, embed_unknown = 0;
    const auto width = static_cast<std::size_t>(w);
    for (std::size_t i = 0; i < codes.size(); ++i) {
        const bool want = codes[i] == 0 || codes[i] == 255;
        const bool geometry = codes[i] != 255;
        embed_unknown += gpu && geometry && lit[i] == 2;
        embed_differ += gpu && geometry && lit[i] != 2 && (lit[i] == 1) != want;
        const std::size_t bottom = (static_cast<std::size_t>(h) - 1 - i / width) * width + i % width;
        mask_differ += (masked[bottom] == 255) != want;
    }
    // The mask from the depth alone (the tools' float depth, no ids, no normals), judged exactly
    // against the true triangles: what reconstructing the point costs (docs/api.md).
    RenderHooks depth_alone;
    depth_alone.external = ExternalFrame{in.world_from_clip, 0, tools.depth_texture(), 0, 0.0f, in.rays};
    ShadowRenderer depth_mask(gs, query_texture_limits(), settings, &depth_alone);
    (void)depth_mask.render(true);
    FrameImages depth_frame = depth_mask.read_back(true);
    depth_frame.triangle = tools.read_back(false).triangle;
    const CheckReport z = check_dump(FrameDump{depth_frame, gs.scene, settings.light, settings.camera.eye, "twolevel", 0});
    glDeleteTextures(1, &mask_texture);
    glDeleteBuffers(1, &vbo);
    glDeleteVertexArrays(1, &vao);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    gl_check("timing the library's paths");
    const double t = median(ms_tools), e = median(ms_embed), m = median(ms_mask);
    nlohmann::json row = {{"tools_ms", t}, {"mask_ms", m}, {"mask_ratio", m / t}, {"mask_differ", mask_differ},
                          {"mask_resume_passes", mask.last_resume_passes()}, {"tools_resume_passes", tools.last_resume_passes()},
                          {"frames", frames}, {"pixels", codes.size()}, {"depth_traced", z.traced},
                          {"depth_holes", z.holes}, {"depth_acne", z.acne}, {"depth_self_hits", z.walk_holes + z.walk_acne},
                          {"depth_ambiguous", z.ambiguous}};
    if (gpu) {
        row["embed_ms"] = e;
        row["embed_depth_pass_ms"] = median(ms_depth);
        row["embed_ratio"] = e / t;
        row["embed_differ"] = embed_differ;
        row["embed_unknown"] = embed_unknown;
        row["embed_may_cut"] = gpu->may_cut_walks();
    } else {
        row["embed_refused"] = refused;
    }
    return row;
}

}  // namespace gridshadow
