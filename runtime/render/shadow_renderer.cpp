#include "shadow_renderer.hpp"

#include <glad/gl.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>

#include "cpu_traverse.hpp"
#include "embedded_shaders.hpp"
#include "framebuffer.hpp"
#include "gpu_timer.hpp"
#include "prepass.hpp"
#include "gl_check.hpp"
#include "gl_loader.hpp"
#include "light_samples.hpp"
#include "resume_passes.hpp"
#include "scene_packing.hpp"
#include "scene_textures.hpp"
#include "walk_variant.hpp"
#include "shader_loader.hpp"
#include "shader_program.hpp"
#include "smooth_normals.hpp"

namespace gridshadow {
namespace {

// The shaders are GLSL 4.00 (version.glsl).
constexpr int kMinGlVersion = 40;

constexpr int kSceneTextureUnit = 4;  // units 0..3: G-buffer, normals and shadow map
constexpr int kBaseColorUnit = kSceneTextureUnit + GpuGrid::kTextureUnits;  // after the scene's

// The shading pass's outputs, one attachment of shade_fbo each, in this order; shade.frag's
// output locations are these (generated GS_OUT_* defines). The cost attachment follows with
// counters, an area light's two after the rest (Impl::out_samples).
enum ShadeOutput : std::size_t { kOutColor, kOutShadow, kOutPosition, kOutOrigin, kOutCost };

// The beam test's bounds per pixel (beam.glsl): pieces of the cone, and steps (a piece, a cell or
// a triangle each) before it gives up and samples.
constexpr int kBeamMaxPieces = 16;
constexpr int kBeamMaxSteps = 160;
// The beam pass's scan pays for itself from about this many samples a pixel: below it, the
// pre-pass's test alone (the cone misses the grid box) is faster (docs/performance.md).
constexpr int kBeamPassMinSamples = 16;

// An area light's frame: what it samples, checked once.
void check_area_settings(const RenderSettings& s) {
    if (!s.light.is_area()) return;
    if (const std::string why = area_light_problem(s.light); !why.empty())
        throw std::invalid_argument(fmt::format("the {} light: {}", light_shape_name(s.light), why));
    if (s.light.directional != (s.light.shape == LightShape::sun))
        throw std::invalid_argument("Light::directional: true for the sun, false for a sphere or rectangle");
    if (s.samples < 1 || s.samples > kMaxLightSamples)
        throw std::invalid_argument(fmt::format("RenderSettings::samples: {} is outside 1..{}", s.samples, kMaxLightSamples));
    if (s.first_sample < 0) throw std::invalid_argument("RenderSettings::first_sample: negative");
    if (s.method == Method::shadowmap)
        throw std::invalid_argument("Method::shadowmap: a shadow map is a point light's; an area light's peer is Method::pcss");
}

// The shadow map's view from the light (its centre for an area light): the transform, and what
// PCSS needs to turn its depths and texels into distances (shade.frag).
struct LightView {
    glm::mat4 clip{1.0f};
    float near_plane = 0.0f, far_plane = 1.0f;
    bool ortho = false;
    float extent = 1.0f;  ///< perspective: tan(half the field of view); ortho: half the width
};

LightView light_view(const Light& light_in, const SceneGeometry& scene) {
    const Light light{light_in.directional, light_in.center()};
    // Fitted to the casters: only they are in the map, and a tight depth range keeps the bias
    // meaningful. Receivers beyond the far plane still compare against it (see shade.frag).
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (std::size_t i = 0; i < scene.triangles.size(); ++i)
        if (scene.caster[i])
            for (const glm::vec3& v : scene.triangles[i]) {
            lo = glm::min(lo, v);
            hi = glm::max(hi, v);
        }
    const glm::vec3 c = 0.5f * (lo + hi);
    const float r = std::max(0.5f * glm::length(hi - lo), 1e-6f);
    if (light.directional) {
        const glm::vec3 d = glm::normalize(light.value);
        const glm::vec3 up = std::abs(d.z) > 0.99f ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1);
        const glm::mat4 view = glm::lookAt(c + d * (2.0f * r), c, up);
        return LightView{glm::ortho(-r, r, -r, r, 0.5f * r, 3.5f * r) * view, 0.5f * r, 3.5f * r, true, r};
    }
    const glm::vec3 to_c = c - light.value;
    const float dist = glm::length(to_c);
    const glm::vec3 up = std::abs(glm::normalize(to_c).z) > 0.99f ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1);
    const float half = dist > r ? std::asin(std::min(1.0f, r / dist)) : glm::radians(80.0f);
    const float near_plane = std::max(1e-4f * dist, dist - r), far_plane = dist + r;
    return LightView{glm::perspective(2.0f * half, 1.0f, near_plane, far_plane) * glm::lookAt(light.value, c, up), near_plane,
                     far_plane, false, std::tan(half)};
}

// PCSS's light size: a sphere's radius, a rectangle's radius of equal area, the sun's tan(angle).
float pcss_light_size(const Light& l) {
    switch (l.shape) {
        case LightShape::sphere: return l.radius;
        case LightShape::rect: return std::sqrt(glm::length(glm::cross(l.edge_u, l.edge_v)) / 3.14159265f);
        case LightShape::sun: return std::tan(l.radius);
        case LightShape::point: return 0.0f;
    }
    return 0.0f;
}

}  // namespace

std::string_view method_name(Method m) {
    switch (m) {
        case Method::twolevel: return "twolevel";
        case Method::uniform: return "uniform";
        case Method::brute: return "brute";
        case Method::shadowmap: return "shadowmap";
        case Method::bvh: return "bvh";
        case Method::pcss: return "pcss";
    }
    return "?";
}

Method parse_method(const std::string& name) {
    for (Method m : {Method::twolevel, Method::uniform, Method::brute, Method::shadowmap, Method::bvh, Method::pcss})
        if (name == method_name(m)) return m;
    throw std::invalid_argument(fmt::format(
        "unknown method '{}' (expected twolevel, uniform, brute, shadowmap, bvh or pcss)", name));
}

struct ShadowRenderer::Impl {
    // The public constructor's grid, kept alive for `scene`; none for the library's own entry.
    std::optional<ShadowGrid> owner;
    RenderSettings settings;
    RenderHooks hooks;
    const SceneGeometry& scene;
    PackedScene packed;
    WalkVariant walk;
    std::unique_ptr<SceneTextures> textures;
    ShaderProgram gbuffer, shade, classify, depth_only;
    ShaderProgram beam;  // an area light's beam pass (beam.glsl), between the pre-pass and the tracing pass
    bool beam_test = false;  // an area light's pre-pass answers the pixels whose cone misses the grid box
    bool beam_pass = false;  // and the beam pass scans the rest
    ResumePasses resume;
    bool prepass = false;
    int last_resume = 0;
    GLuint vao = 0, vbo = 0, empty_vao = 0;
    // G-buffer: triangle id (R32I, -1 = none) and depth; shading: colour, shadow code, the
    // visible point (recorded on request), optional cost; shadow map: depth only.
    std::optional<Framebuffer> gbuffer_fbo, shade_fbo, map_fbo;
    bool positions_recorded = false;
    GpuTimer timer;
    LightView light_clip;
    GLsizei vertex_count = 0;
    float scene_radius = 1.0f;
    GridLevel packed_grid;
    int max_texture_size = 0;
    bool smooth = false;  // smooth shading: the G-buffer's second attachment holds normals
    bool area = false;    // an area light: samples and the beam test (shade.frag's GS_AREA_LIGHT)
    std::size_t out_samples = 0, out_sample_ray = 0;  // its attachments
    GLuint base_color_texture = 0;  // a scene format's colours (0: the default albedo)
    int base_color_width = 0;

    Impl(std::optional<ShadowGrid> keep, const GridScene& gs, const TextureLimits& limits,
         const RenderSettings& s, const RenderHooks* h)
        : owner(std::move(keep)), settings(s), hooks(h ? *h : RenderHooks{}), scene(gs.scene), packed(pack_scene(gs, limits)), packed_grid(gs.grid.coarse),
          max_texture_size(limits.max_size) {
        // A BVH is traced by Method::bvh and by nothing else (the packing packs it in place of the
        // grid wherever the scene has one).
        if (s.method == Method::pcss && !s.light.is_area())
            throw std::invalid_argument("Method::pcss: soft shadows of an area light (a sphere, a rectangle or the sun)");
        if (!uses_shadow_map(s.method) && (s.method == Method::bvh) != !gs.bvh.empty())
            throw std::invalid_argument(s.method == Method::bvh
                                            ? "Method::bvh traces a BVH: build the grid with BuildSettings::bvh"
                                            : fmt::format("Method::{} traces a grid, and this one was built for Method::bvh "
                                                          "(BuildSettings::bvh)",
                                                          method_name(s.method)));
        check_area_settings(s);
        const std::optional<ExternalFrame>& external = hooks.external;
        // A caller's frame (ShadowMask) takes one ray a pixel: its light must be a point or a sun.
        if (external && s.light.is_area())
            throw std::invalid_argument("ShadowMask: an area light's soft shadows are ShadowRenderer's; give a point or "
                                        "directional light");
        area = s.light.is_area();
        textures = std::make_unique<SceneTextures>(packed);
        const bool shadowmap = uses_shadow_map(s.method);
        WalkRequest request = walk_request(s);
        if (area) {
            // A pixel's samples share one invocation: no resume state per sample, cuts noticed.
            request.resume = false;
            request.notice_cuts = true;
            request.walks_per_pixel = s.samples;
        }
        walk = decide_walk(packed, gs.grid, request);
        std::string defines = packed.defines + walk.defines();
        out_samples = kOutCost + (s.walk.counters ? 1 : 0);
        out_sample_ray = out_samples + 1;
        // The beam test scans cells: a grid of more than one cell (not the BVH peer).
        beam_test = area && !shadowmap && s.beam_test && s.walk.trace && !packed.variant.bvh && !walk.single_cell;
        beam_pass = beam_test && s.samples >= kBeamPassMinSamples;
        if (area)
            defines += fmt::format("#define GS_AREA_LIGHT 1\n#define GS_OUT_SAMPLES {}\n#define GS_OUT_SAMPLE_RAY {}\n",
                                   out_samples, out_sample_ray);
        if (beam_test)
            defines += fmt::format("#define GS_BEAM_TEST 1\n#define GS_BEAM_MAX_PIECES {}\n#define GS_BEAM_MAX_STEPS {}\n",
                                   kBeamMaxPieces, kBeamMaxSteps);
        defines += fmt::format("#define GS_METHOD_SHADOWMAP {}\n#define GS_PCSS {}\n", shadowmap ? 1 : 0,
                               s.method == Method::pcss ? 1 : 0);
        if (!s.skip_facing_away) defines += "#define GS_TRACE_FACING_AWAY 1\n";
        const bool from_depth = external && external->triangle_texture == 0;
        defines += fmt::format("#define GS_DEPTH_ONLY {}\n#define GS_DEPTH_NORMALS {}\n", from_depth ? 1 : 0,
                               from_depth && external->normal_texture != 0 ? 1 : 0);
        defines += fmt::format(
            "#define GS_OUT_COLOR {}\n#define GS_OUT_SHADOW {}\n#define GS_OUT_POSITION {}\n#define GS_OUT_ORIGIN {}\n"
            "#define GS_OUT_COST {}\n",
            static_cast<int>(kOutColor), static_cast<int>(kOutShadow), static_cast<int>(kOutPosition),
            static_cast<int>(kOutOrigin), static_cast<int>(kOutCost));
        auto load = [&](std::vector<std::string> names) {
            return load_shader_sources(shaders::embedded_file, names, s.shader_dir);
        };
        // A scene format's base colours, one RGBA8 texel per triangle, rows of base_color_width.
        if (!external && !scene.base_color.empty() && scene.base_color.size() == scene.triangles.size()) {
            base_color_width = static_cast<int>(std::min<std::size_t>(scene.base_color.size(),
                                                                       static_cast<std::size_t>(std::min(limits.max_size, 4096))));
            const std::size_t rows = (scene.base_color.size() + static_cast<std::size_t>(base_color_width) - 1) /
                                     static_cast<std::size_t>(base_color_width);
            std::vector<uint8_t> texels(rows * static_cast<std::size_t>(base_color_width) * 4, 255);
            for (std::size_t i = 0; i < scene.base_color.size(); ++i)
                for (int c = 0; c < 3; ++c)
                    texels[4 * i + static_cast<std::size_t>(c)] =
                        static_cast<uint8_t>(std::lround(255.0f * std::clamp(scene.base_color[i][c], 0.0f, 1.0f)));
            glGenTextures(1, &base_color_texture);
            glBindTexture(GL_TEXTURE_2D, base_color_texture);
            glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
            glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, base_color_width, static_cast<GLsizei>(rows), 0, GL_RGBA,
                         GL_UNSIGNED_BYTE, texels.data());
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);  // complete for texelFetch
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
            glBindTexture(GL_TEXTURE_2D, 0);
            defines += fmt::format("#define GS_BASE_COLOR 1\n#define GS_BASE_COLOR_WIDTH {}\n", base_color_width);
        }
        // Smooth shading needs the G-buffer's normals; a caller's frame (ShadowMask) has no colour.
        smooth = s.shading == Shading::smooth && !external;
        const std::string gbuffer_defines = smooth ? "#define GS_SMOOTH_SHADING 1\n" : "";
        if (smooth) defines += gbuffer_defines + (s.terminator_fix ? "#define GS_TERMINATOR_FIX 1\n" : "");
        gbuffer = ShaderProgram(ProgramSources{"gbuffer", load({"gbuffer.vert"}), load({"gbuffer.frag"}), {}, gbuffer_defines});
        shade = ShaderProgram(ProgramSources{"shade", load({"fullscreen.vert"}),
                               load(trace_shader_files("shade.frag", packed.variant.bvh)), {}, defines});
        // The pre-pass answers pixels by one ray: an area light's take many.
        prepass = beam_test || (!shadowmap && !area && use_prepass(s.prepass, gs, walk.single_cell, walk.focus_big > 0));
        if (prepass)
            classify = ShaderProgram(ProgramSources{"shade (pre-pass)", load({"fullscreen.vert"}),
                                                    load(trace_shader_files("shade.frag", packed.variant.bvh)), {},
                                                    defines + "#define GS_CLASSIFY_PASS 1\n"});
        if (beam_pass)
            beam = ShaderProgram(ProgramSources{"shade (beam pass)", load({"fullscreen.vert"}),
                                                load(trace_shader_files("shade.frag", false)), {},
                                                defines + "#define GS_BEAM_PASS 1\n"});
        resume = ResumePasses::build("shade", "shade.frag", defines, s.shader_dir, kOutShadow,
                                     s.walk.counters ? std::optional<std::size_t>(kOutCost) : std::nullopt,
                                     walk.max_resume_passes);
        if (shadowmap)
            depth_only = ShaderProgram(ProgramSources{"shadowmap", load({"shadowmap.vert"}), load({"shadowmap.frag"}), {}, ""});

        // Positions, and with smooth shading each corner's normal after them (interleaved).
        std::vector<glm::vec3> normals = smooth ? smooth_corner_normals(scene, s.crease_degrees) : std::vector<glm::vec3>{};
        // The file's own normals where it has them (the import's, hierarchy applied).
        if (smooth && scene.corner_normals.size() == normals.size())
            for (std::size_t i = 0; i < normals.size(); ++i)
                if (scene.corner_normals[i] != glm::vec3(0.0f)) normals[i] = scene.corner_normals[i];
        const int stride = smooth ? 6 : 3;
        std::vector<float> vertices;
        vertices.reserve(scene.triangles.size() * 3 * static_cast<std::size_t>(stride));
        glm::vec3 lo(INFINITY), hi(-INFINITY);
        for (std::size_t t = 0; t < scene.triangles.size(); ++t)
            for (int k = 0; k < 3; ++k) {
                const glm::vec3& v = scene.triangles[t][k];
                vertices.insert(vertices.end(), {v.x, v.y, v.z});
                if (smooth) {
                    const glm::vec3& n = normals[3 * t + static_cast<std::size_t>(k)];
                    vertices.insert(vertices.end(), {n.x, n.y, n.z});
                }
                lo = glm::min(lo, v);
                hi = glm::max(hi, v);
            }
        scene_radius = view_radius(s.camera, Bounds{lo, hi});
        vertex_count = static_cast<GLsizei>(scene.triangles.size() * 3);
        glGenVertexArrays(1, &vao);
        glBindVertexArray(vao);
        glGenBuffers(1, &vbo);
        glBindBuffer(GL_ARRAY_BUFFER, vbo);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)),
                     vertices.data(), GL_STATIC_DRAW);
        const auto stride_bytes = static_cast<GLsizei>(stride * sizeof(float));
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride_bytes, nullptr);
        if (smooth) {
            glEnableVertexAttribArray(1);
            glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride_bytes, reinterpret_cast<const void*>(3 * sizeof(float)));
        }
        glGenVertexArrays(1, &empty_vao);
        glBindVertexArray(0);

        gbuffer_fbo.emplace(s.width, s.height, smooth ? std::vector<GLenum>{GL_R32I, GL_RG16F} : std::vector<GLenum>{GL_R32I},
                            true);
        std::vector<GLenum> shade_formats(kOutCost);
        shade_formats[kOutColor] = GL_RGBA8;
        shade_formats[kOutShadow] = GL_R8UI;
        shade_formats[kOutPosition] = GL_RGBA32F;
        shade_formats[kOutOrigin] = GL_RGBA32F;
        if (s.walk.counters) shade_formats.push_back(GL_RG32UI);  // kOutCost
        if (area) {
            shade_formats.push_back(GL_RGBA32UI);  // out_samples
            shade_formats.push_back(GL_RGBA32F);   // out_sample_ray
        }
        shade_fbo.emplace(s.width, s.height, shade_formats, false, prepass || resume.active());
        if (shadowmap) {
            map_fbo.emplace(s.shadowmap_size, s.shadowmap_size, std::vector<GLenum>{}, true);
            light_clip = light_view(s.light, scene);
        }
        gl_check("creating the renderer");
    }

    ~Impl() {
        glDeleteTextures(1, &base_color_texture);
        glDeleteBuffers(1, &vbo);
        glDeleteVertexArrays(1, &vao);
        glDeleteVertexArrays(1, &empty_vao);
    }

    double render(bool record_positions) {
        const RenderSettings& s = settings;
        timer.begin();
        if (uses_shadow_map(s.method)) {
            map_fbo->clear();
            glEnable(GL_DEPTH_TEST);
            depth_only.use();
            depth_only.set("u_light_clip_from_world", light_clip.clip);
            glBindVertexArray(vao);
            // Only casters cast: they come first in id order unless a scene interleaves them,
            // so draw each run of casters.
            GLint first = -1;
            for (std::size_t i = 0; i <= scene.caster.size(); ++i) {
                const bool c = i < scene.caster.size() && scene.caster[i];
                if (c && first < 0) first = static_cast<GLint>(i);
                if (!c && first >= 0) {
                    glDrawArrays(GL_TRIANGLES, first * 3, static_cast<GLsizei>(i - first) * 3);
                    first = -1;
                }
            }
        }
        if (!hooks.external) {
            // Only what is read where nothing is drawn: ids (-1 = no geometry) and depth.
            gbuffer_fbo->clear_color(0, glm::ivec4(-1));
            gbuffer_fbo->clear_depth(1.0f);
            glEnable(GL_DEPTH_TEST);
            glDepthFunc(GL_LESS);
            gbuffer.use();
            gbuffer.set("u_clip_from_world",
                        s.camera.clip_from_world(static_cast<float>(s.width) / s.height, scene_radius));
            glBindVertexArray(vao);
            glDrawArrays(GL_TRIANGLES, 0, vertex_count);
        }

        shade_fbo->bind();
        std::vector<bool> outputs(shade_fbo->color_count(), true);
        outputs[kOutPosition] = record_positions;
        outputs[kOutOrigin] = record_positions;
        if (area) outputs[out_sample_ray] = record_positions;
        shade_fbo->set_draw_buffers(outputs);
        positions_recorded = record_positions;
        glDisable(GL_DEPTH_TEST);
        const ExternalFrame* ext = hooks.external ? &*hooks.external : nullptr;
        const bool depth_only = ext && ext->triangle_texture == 0;
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D, !ext ? gbuffer_fbo->color_texture(0) : depth_only ? ext->depth_texture : ext->triangle_texture);
        if (depth_only && ext->normal_texture) {
            glActiveTexture(GL_TEXTURE1);
            glBindTexture(GL_TEXTURE_2D, ext->normal_texture);
        }
        if (smooth) {
            glActiveTexture(GL_TEXTURE3);
            glBindTexture(GL_TEXTURE_2D, gbuffer_fbo->color_texture(1));
        }
        if (base_color_texture) {
            glActiveTexture(GL_TEXTURE0 + kBaseColorUnit);
            glBindTexture(GL_TEXTURE_2D, base_color_texture);
        }
        if (uses_shadow_map(s.method)) {
            glActiveTexture(GL_TEXTURE2);
            glBindTexture(GL_TEXTURE_2D, map_fbo->depth_texture());
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        }
        const ViewRays view = !ext          ? ViewRays{s.camera.eye, s.camera.pixel_rays(s.width, s.height)}
                              : ext->rays ? *ext->rays
                                          : view_rays(ext->world_from_clip, s.width, s.height);
        const PixelRays& rays = view.rays;
        for (const ShaderProgram* p : std::initializer_list<const ShaderProgram*>{&classify, &beam, &shade, &resume.program()}) {
            if ((p == &classify && !prepass) || (p == &beam && !beam_pass) || (p == &resume.program() && !resume.active()))
                continue;
            p->use();
            if (depth_only) {
                p->set("u_depth", 0);
                p->set("u_normals", 1);
                p->set("u_world_from_clip", ext->world_from_clip);
                p->set("u_viewport", glm::vec2(static_cast<float>(s.width), static_cast<float>(s.height)));
                p->set("u_depth_quantum", ext->depth_quantum);
            } else {
                p->set("u_gbuffer_triangle", 0);
            }
            if (smooth) p->set("u_shading_normal", 3);
            if (base_color_texture) p->set("u_base_color", kBaseColorUnit);
            if (uses_shadow_map(s.method)) {
                p->set("u_shadow_map", 2);
                p->set("u_light_clip_from_world", light_clip.clip);
                if (s.method == Method::pcss) {
                    p->set("u_map_near", light_clip.near_plane);
                    p->set("u_map_far", light_clip.far_plane);
                    p->set("u_map_ortho", light_clip.ortho ? 1 : 0);
                    p->set("u_map_extent", light_clip.extent);
                    p->set("u_pcss_light_size", pcss_light_size(s.light));
                }
                p->set("u_shadow_bias", s.shadowmap_bias);
            }
            textures->bind(*p, kSceneTextureUnit);
            if (resume.active()) set_resume_uniforms(*p);
            if (hooks.extra_bindings) hooks.extra_bindings(*p, packed);
            p->set("gs_grid_origin", packed_grid.origin);
            p->set("gs_grid_cell_size", packed_grid.cell_size);
            p->set("gs_grid_res", packed_grid.resolution);
            p->set("gs_plane_stray", packed.plane_stray);
            p->set("u_eye", view.eye);
            p->set("u_ray_corner", rays.corner);
            p->set("u_ray_dx", rays.dx);
            p->set("u_ray_dy", rays.dy);
            p->set("u_light", glm::vec4(s.light.center(), s.light.directional ? 0.0f : 1.0f));
            if (area) {
                const AreaLightParams a = area_light_params(s.light);
                p->set("u_area_shape", a.shape);
                p->set("u_area_center", a.center);
                p->set("u_area_radius2", a.radius2);
                p->set("u_area_corner", a.corner);
                p->set("u_area_edge_u", a.edge_u);
                p->set("u_area_edge_v", a.edge_v);
                p->set("u_sun_axis", a.sun_axis);
                p->set("u_sun_one_minus_cos", a.sun_one_minus_cos);
                p->set("u_samples", s.samples);
                p->set("u_first_sample", s.first_sample);
                p->set("u_cap_probe", 2);
            }
        }
        glBindVertexArray(empty_vao);
        // The pre-pass answers the pixels that need no walk; the tracing pass shades the rest.
        if (prepass) draw_prepass(*shade_fbo, classify);
        if (beam_pass) draw_stencil_pass(beam);
        shade.use();
        resume.before_trace(*shade_fbo);
        glDrawArrays(GL_TRIANGLES, 0, 3);
        last_resume = resume.draw(*shade_fbo, prepass);
        if (prepass) end_prepass();
        timer.end();
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        gl_check("rendering a frame");
        return timer.elapsed_ms();
    }
};

namespace {

// A caller's R32I texture, row 0 the top row as every FrameImages image.
std::vector<int32_t> read_triangle_texture(GLuint texture, int width, int height) {
    std::vector<int32_t> bottom_up(static_cast<std::size_t>(width) * height), top_down(bottom_up.size());
    GLint previous = 0;
    glGetIntegerv(GL_TEXTURE_BINDING_2D, &previous);
    glBindTexture(GL_TEXTURE_2D, texture);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glGetTexImage(GL_TEXTURE_2D, 0, GL_RED_INTEGER, GL_INT, bottom_up.data());
    glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(previous));
    const auto w = static_cast<std::size_t>(width);
    for (std::size_t y = 0; y < static_cast<std::size_t>(height); ++y)
        std::copy_n(bottom_up.begin() + static_cast<std::ptrdiff_t>((height - 1 - y) * w), w,
                    top_down.begin() + static_cast<std::ptrdiff_t>(y * w));
    gl_check("reading the caller's triangle ids");
    return top_down;
}

}  // namespace

WalkRequest walk_request(const RenderSettings& s) {
    WalkRequest r = s.walk;
    r.resume = r.resume && !uses_shadow_map(s.method);  // a shadow map traces no walk to resume
    return r;
}

ShadowRenderer::ShadowRenderer(const GridScene& gs, const TextureLimits& limits, const RenderSettings& settings,
                               const RenderHooks* hooks)
    : impl_(std::make_unique<Impl>(std::nullopt, gs, limits, settings, hooks)) {}

ShadowRenderer::ShadowRenderer(const ShadowGrid& grid, const GetProcAddress& get_proc_address,
                               const RenderSettings& settings, int max_texture_size) {
    if (get_proc_address) load_gl_entry_points(get_proc_address, kMinGlVersion);
    TextureLimits limits = query_texture_limits();
    if (max_texture_size > 0) limits = limits.capped(max_texture_size);
    impl_ = std::make_unique<Impl>(grid, grid.data(), limits, settings, nullptr);
}

ShadowRenderer::~ShadowRenderer() = default;

double ShadowRenderer::render(bool record_positions) { return impl_->render(record_positions); }

FrameImages ShadowRenderer::read_back(bool positions) const {
    const Impl& m = *impl_;
    FrameImages f;
    f.width = m.settings.width;
    f.height = m.settings.height;
    // Integers come back through their integer attachments (docs/design.md §8), never recomputed.
    f.rgba = m.shade_fbo->read_color<uint8_t>(kOutColor);
    f.shadow = m.shade_fbo->read_color<uint8_t>(kOutShadow);
    const std::optional<ExternalFrame>& external = m.hooks.external;
    if (!external) {
        f.triangle = m.gbuffer_fbo->read_color<int32_t>(0);
    } else if (external->triangle_texture != 0) {
        f.triangle = read_triangle_texture(external->triangle_texture, f.width, f.height);
    } else {
        // The depth alone names no triangle: 0 wherever there is geometry.
        f.triangle.resize(f.shadow.size());
        for (std::size_t i = 0; i < f.shadow.size(); ++i) f.triangle[i] = f.shadow[i] == 255 ? -1 : 0;
    }
    if (positions) {
        if (!m.positions_recorded)
            throw std::logic_error("ShadowRenderer::read_back: the last frame recorded no positions (render(true))");
        const auto p4 = m.shade_fbo->read_color<float>(kOutPosition);
        f.position.resize(f.triangle.size() * 3);
        for (std::size_t i = 0; i < f.triangle.size(); ++i)
            for (std::size_t k = 0; k < 3; ++k)
                f.position[3 * i + k] = f.triangle[i] < 0 ? NAN : p4[4 * i + k];
        f.ray = m.shade_fbo->read_color<float>(kOutOrigin);
    }
    if (m.settings.walk.counters) f.cost = m.shade_fbo->read_color<uint32_t>(kOutCost);
    if (m.area) {
        f.samples = m.shade_fbo->read_color<uint32_t>(m.out_samples);
        if (positions) f.sample_ray = m.shade_fbo->read_color<float>(m.out_sample_ray);
    }
    return f;
}

const PackedScene& ShadowRenderer::packed() const { return impl_->packed; }

const WalkVariant& ShadowRenderer::walk() const { return impl_->walk; }

int ShadowRenderer::last_resume_passes() const { return impl_->last_resume; }

int ShadowRenderer::max_resume_passes() const { return impl_->resume.max_passes(); }

unsigned ShadowRenderer::last_unfinished_pixels() const { return impl_->resume.unfinished(); }

void ShadowRenderer::set_view(const Camera& camera, const Light& light) {
    if (light.is_area() != impl_->settings.light.is_area())
        throw std::invalid_argument("ShadowRenderer::set_view: an area light for a renderer built for a point light, or "
                                    "the other way round (build another)");
    RenderSettings changed = impl_->settings;
    changed.light = light;
    check_area_settings(changed);
    impl_->settings.camera = camera;
    impl_->settings.light = light;
    if (uses_shadow_map(impl_->settings.method)) impl_->light_clip = light_view(light, impl_->scene);
}

void ShadowRenderer::set_external(const ExternalFrame& frame, const Light& light) {
    std::optional<ExternalFrame>& e = impl_->hooks.external;
    if (!e || (e->triangle_texture == 0) != (frame.triangle_texture == 0) ||
        (e->normal_texture == 0) != (frame.normal_texture == 0))
        throw std::logic_error("ShadowRenderer::set_external: another kind of frame than the renderer was built for");
    if (light.is_area())
        throw std::invalid_argument("ShadowMask: an area light's soft shadows are ShadowRenderer's; give a point or "
                                    "directional light");
    e = frame;
    impl_->settings.light = light;
}

void ShadowRenderer::set_first_sample(int first_sample) {
    if (first_sample < 0) throw std::invalid_argument("ShadowRenderer::set_first_sample: negative");
    impl_->settings.first_sample = first_sample;
}

bool ShadowRenderer::uses_prepass() const { return impl_->prepass; }

int ShadowRenderer::focus_big_casters() const { return impl_->prepass ? impl_->walk.focus_big : 0; }

const RenderSettings& ShadowRenderer::settings() const { return impl_->settings; }

unsigned ShadowRenderer::color_texture() const { return impl_->shade_fbo->color_texture(kOutColor); }
unsigned ShadowRenderer::shadow_texture() const { return impl_->shade_fbo->color_texture(kOutShadow); }
unsigned ShadowRenderer::triangle_texture() const { return impl_->gbuffer_fbo->color_texture(0); }
unsigned ShadowRenderer::depth_texture() const { return impl_->gbuffer_fbo->depth_texture(); }

unsigned ShadowRenderer::cost_texture() const {
    return impl_->settings.walk.counters ? impl_->shade_fbo->color_texture(kOutCost) : 0u;
}

int ShadowRenderer::max_texture_size() const { return impl_->max_texture_size; }

int ShadowRenderer::texture_pages() const {
    return impl_->packed.pages() + (uses_shadow_map(impl_->settings.method) ? 1 : 0);
}

int64_t ShadowRenderer::texture_bytes() const {
    const int64_t map = uses_shadow_map(impl_->settings.method)
                            ? int64_t{impl_->settings.shadowmap_size} * impl_->settings.shadowmap_size * 4
                            : 0;
    return impl_->packed.bytes() + map;
}

}  // namespace gridshadow
