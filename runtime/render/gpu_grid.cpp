#include <gridshadow/gpu_grid.hpp>

#include <glad/gl.h>

#include <stdexcept>

#include <fmt/format.h>
#include <glm/gtc/type_ptr.hpp>

#include <gridshadow/shadow_grid.hpp>

#include "cpu_traverse.hpp"
#include "embedded_shaders.hpp"
#include "gl_check.hpp"
#include "gl_loader.hpp"
#include "scene_packing.hpp"
#include "scene_textures.hpp"
#include "shader_loader.hpp"
#include "walk_variant.hpp"

namespace gridshadow {

namespace {

// glProgramUniform: the caller's program is set without being made current.
constexpr int kMinGlVersion = 41;

// An include cannot resume a cut walk (no passes of its own), but notices one.
WalkVariant include_walk(const PackedScene& packed, const TwoLevelGrid& grid, int emulate_loop_cap) {
    WalkRequest request;
    request.resume = false;
    request.notice_cuts = true;
    request.emulate_loop_cap = emulate_loop_cap;
    return decide_walk(packed, grid, request);
}

// The include: the walk's files without version.glsl (the caller's shader has its own #version)
// and without a main; gridshadow_include.glsl, the public functions, is the last of them.
std::string include_text(const PackedScene& packed, const WalkVariant& walk) {
    std::string text = "// gridshadow shader include (generated for one grid and one context)\n";
    text += packed.defines + walk.defines();
    text += "#define GS_METHOD_SHADOWMAP 0\n";
    std::vector<std::string> files = trace_shader_files("", packed.variant.bvh);
    files.erase(files.begin());  // version.glsl
    files.pop_back();            // no main
    // An area light's sampling and beam test are the renderer's own passes (shade.frag), not the
    // include's.
    std::erase_if(files, [](const std::string& f) { return f == "light_samples.glsl" || f == "beam.glsl"; });
    for (const std::string& f : files) {
        text += load_shader_text(shaders::embedded_file, f, std::nullopt);
        if (!text.ends_with('\n')) text += '\n';
    }
    return text;
}

}  // namespace

struct GpuGrid::Impl {
    PackedScene packed;
    SceneTextures textures;
    std::string glsl;
    GridLevel coarse;
    int first_unit = 0;

    WalkVariant walk;

    Impl(const GridScene& gs, const PackedScene& p, int unit, int emulate_loop_cap)
        : packed(p), textures(packed), coarse(gs.grid.coarse), first_unit(unit),
          walk(include_walk(packed, gs.grid, emulate_loop_cap)) {
        glsl = include_text(packed, walk);
    }
};

namespace {

PackedScene pack_for_include(const GridScene& gs, const GpuGridOptions& o) {
    TextureLimits limits = query_texture_limits();
    if (o.max_texture_size > 0) limits = limits.capped(o.max_texture_size);
    return pack_scene(gs, limits);
}

}  // namespace

GpuGrid::GpuGrid(const ShadowGrid& grid, const GetProcAddress& get_proc_address, const GpuGridOptions& options) {
    load_gl_entry_points(get_proc_address, kMinGlVersion);
    GLint units = 0;
    glGetIntegerv(GL_MAX_COMBINED_TEXTURE_IMAGE_UNITS, &units);
    if (options.first_texture_unit < 0 || options.first_texture_unit + kTextureUnits > units)
        throw std::runtime_error(fmt::format("gridshadow: texture units {}..{} are out of range: the context has {}",
                                             options.first_texture_unit, options.first_texture_unit + kTextureUnits - 1,
                                             units));
    const GridScene& gs = grid.data();
    impl_ = std::make_unique<Impl>(gs, pack_for_include(gs, options), options.first_texture_unit, options.emulate_loop_cap);
    gl_check("uploading the grid");
}

GpuGrid::~GpuGrid() = default;
GpuGrid::GpuGrid(GpuGrid&&) noexcept = default;
GpuGrid& GpuGrid::operator=(GpuGrid&&) noexcept = default;

const std::string& GpuGrid::glsl() const { return impl_->glsl; }

int GpuGrid::first_texture_unit() const { return impl_->first_unit; }

bool GpuGrid::may_cut_walks() const { return impl_->walk.notice_cuts_only; }

std::size_t GpuGrid::gpu_bytes() const { return impl_->textures.bytes(); }

void GpuGrid::bind(unsigned program) const {
    const Impl& m = *impl_;
    if (!glIsProgram(program)) throw std::runtime_error(fmt::format("gridshadow: bind({}): not a program", program));
    m.textures.bind_units(m.first_unit);
    m.textures.point_samplers(program, m.first_unit);
    glProgramUniform3fv(program, glGetUniformLocation(program, "gs_grid_origin"), 1, glm::value_ptr(m.coarse.origin));
    glProgramUniform3fv(program, glGetUniformLocation(program, "gs_grid_cell_size"), 1,
                        glm::value_ptr(m.coarse.cell_size));
    glProgramUniform3iv(program, glGetUniformLocation(program, "gs_grid_res"), 1, glm::value_ptr(m.coarse.resolution));
}

}  // namespace gridshadow
