#include "segment_tracer.hpp"

#include <glad/gl.h>

#include <bit>
#include <optional>

#include <fmt/format.h>

#include "embedded_shaders.hpp"
#include "framebuffer.hpp"
#include "gl_check.hpp"
#include "gpu_timer.hpp"
#include "scene_packing.hpp"
#include "scene_textures.hpp"
#include "shader_loader.hpp"
#include "shader_program.hpp"

namespace gridshadow {

struct SegmentTracer::Impl {
    PackedScene packed;
    SceneTextures textures;
    ShaderProgram program;
    GridLevel coarse;
    GpuTimer timer;
    GLuint vao = 0;
    double ms = 0.0;
    bool counters = false;
    std::vector<glm::uvec2> last_counters;

    Impl(const GridScene& gs, const TextureLimits& limits, const std::optional<std::filesystem::path>& dir,
         bool with_counters)
        : packed(pack_scene(gs, limits)), textures(packed), coarse(gs.grid.coarse), counters(with_counters) {
        const std::string defines = packed.defines +
                                    "#define GS_CLIP 1\n#define GS_SKIP_EMPTY 1\n#define GS_METHOD_SHADOWMAP 0\n" +
                                    (counters ? "#define GS_COUNTERS 1\n" : "");
        auto load = [&](std::vector<std::string> names) {
            return load_shader_sources(shaders::embedded_file, names, dir);
        };
        program = ShaderProgram(ProgramSources{
            "segments", load({"fullscreen.vert"}),
            load(trace_shader_files("segments.frag")), {}, defines});
        glGenVertexArrays(1, &vao);
    }
    ~Impl() { glDeleteVertexArrays(1, &vao); }
};

SegmentTracer::SegmentTracer(const GridScene& gs, const TextureLimits& limits,
                             const std::optional<std::filesystem::path>& shader_dir, bool counters)
    : impl_(std::make_unique<Impl>(gs, limits, shader_dir, counters)) {}

SegmentTracer::~SegmentTracer() = default;

double SegmentTracer::last_ms() const { return impl_->ms; }

const std::vector<glm::uvec2>& SegmentTracer::last_counters() const { return impl_->last_counters; }

std::vector<uint8_t> SegmentTracer::trace(const std::vector<ShadowRay>& rays) {
    Impl& m = *impl_;
    if (rays.empty()) return {};
    const int columns = 1024;
    const int rows = static_cast<int>((rays.size() + columns - 1) / columns);
    std::vector<float> texels(static_cast<std::size_t>(rows) * columns * 8, 0.0f);
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const ShadowRay& r = rays[i];
        float* t = &texels[i * 8];
        t[0] = r.origin.x;
        t[1] = r.origin.y;
        t[2] = r.origin.z;
        t[3] = std::bit_cast<float>(static_cast<int32_t>(r.exclude));
        t[4] = r.dir.x;
        t[5] = r.dir.y;
        t[6] = r.dir.z;
        t[7] = r.t_max;
    }
    GLuint input = 0;
    glGenTextures(1, &input);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, input);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, 2 * columns, rows, 0, GL_RGBA, GL_FLOAT, texels.data());
    Framebuffer out(columns, rows, m.counters ? std::vector<GLenum>{GL_R8UI, GL_RG32UI} : std::vector<GLenum>{GL_R8UI}, false);
    out.bind();
    m.program.use();
    m.program.set("u_segments", 0);
    m.program.set("u_columns", columns);
    m.program.set("u_count", static_cast<int>(rays.size()));
    m.program.set("u_grid_origin", m.coarse.origin);
    m.program.set("u_grid_cell_size", m.coarse.cell_size);
    m.program.set("u_grid_res", m.coarse.resolution);
    m.textures.bind(m.program, 4);
    glBindVertexArray(m.vao);
    m.timer.begin();
    glDrawArrays(GL_TRIANGLES, 0, 3);
    m.timer.end();
    m.ms = m.timer.elapsed_ms();
    // read_color returns row 0 = top; segments were laid out with row 0 = bottom (gl_FragCoord).
    const std::vector<uint8_t> top_first = out.read_color<uint8_t>(0);
    const std::vector<uint32_t> cost = m.counters ? out.read_color<uint32_t>(1) : std::vector<uint32_t>{};
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteTextures(1, &input);
    gl_check("tracing segments");
    std::vector<uint8_t> result(rays.size());
    m.last_counters.assign(m.counters ? rays.size() : 0, glm::uvec2(0));
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const std::size_t row = i / columns, col = i % columns;
        const std::size_t px = (static_cast<std::size_t>(rows) - 1 - row) * columns + col;
        result[i] = top_first[px];
        if (m.counters) m.last_counters[i] = glm::uvec2(cost[2 * px], cost[2 * px + 1]);
    }
    return result;
}

}  // namespace gridshadow
