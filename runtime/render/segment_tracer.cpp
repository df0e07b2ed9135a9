#include "segment_tracer.hpp"

#include <glad/gl.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "embedded_shaders.hpp"
#include "framebuffer.hpp"
#include "gl_check.hpp"
#include "resume_passes.hpp"
#include "scene_packing.hpp"
#include "scene_textures.hpp"
#include "shader_loader.hpp"
#include "shader_program.hpp"
#include "walk_variant.hpp"

namespace gridshadow {

namespace {
// llvmpipe shades 8 pixels at once (SegmentTracer::kSimdGroup): a 4x2 half of a 4x4 block.
// Segments come in frame order (neighbours on screen are neighbours in the list), so 16
// consecutive segments fill one 4x4 block and every SIMD group holds rays from neighbouring
// pixels, as in the frame pass; a plain row-major layout would pair each ray with one a whole
// texture row later. segment_index() in segments.frag is the inverse.
constexpr int kBlock = 4;

glm::ivec2 segment_pixel(std::size_t i, int columns) {
    const std::size_t per_block = kBlock * kBlock, blocks_per_row = static_cast<std::size_t>(columns / kBlock);
    const std::size_t block = i / per_block, j = i % per_block;
    return {static_cast<int>((block % blocks_per_row) * kBlock + j % kBlock),
            static_cast<int>((block / blocks_per_row) * kBlock + j / kBlock)};
}
}  // namespace

struct SegmentTracer::Impl {
    PackedScene packed;
    WalkVariant walk;
    SceneTextures textures;
    ShaderProgram classify, program;
    ResumePasses resume;
    GridLevel coarse;
    GLuint vao = 0;
    double ms = 0.0;
    bool counters = false;
    bool prepass = false;
    int last_resume = 0;
    std::vector<glm::uvec2> last_counters;
    // Kept from one trace() to the next of the same size: a new target's first writes would
    // page-fault its memory in inside the timed passes.
    std::optional<Framebuffer> out;

    Impl(const GridScene& gs, const TextureLimits& limits, const SegmentTracerOptions& o)
        : packed(pack_scene(gs, limits)), textures(packed), coarse(gs.grid.coarse), counters(o.counters) {
        WalkRequest request;
        request.counters = counters;
        request.trace = o.walk;
        request.emulate_loop_cap = o.emulate_loop_cap;
        walk = decide_walk(packed, gs.grid, request);
        prepass = use_prepass(o.prepass, gs, walk.single_cell, walk.focus_big > 0);
        const auto& dir = o.shader_dir;
        const std::string defines = packed.defines + walk.defines() + "#define GS_METHOD_SHADOWMAP 0\n" +
                                    fmt::format("#define GS_SEGMENT_BLOCK {}\n", kBlock);
        auto load = [&](std::vector<std::string> names) {
            return load_shader_sources(shaders::embedded_file, names, dir);
        };
        if (prepass)
            classify = ShaderProgram(ProgramSources{"segments (pre-pass)", load({"fullscreen.vert"}),
                                                    load(trace_shader_files("segments.frag", packed.variant.bvh)), {},
                                                    defines + "#define GS_CLASSIFY_PASS 1\n"});
        program = ShaderProgram(ProgramSources{
            "segments", load({"fullscreen.vert"}),
            load(trace_shader_files("segments.frag", packed.variant.bvh)), {}, defines});
        resume = ResumePasses::build("segments", "segments.frag", defines, dir, 0,
                                     counters ? std::optional<std::size_t>(1) : std::nullopt, walk.max_resume_passes);
        glGenVertexArrays(1, &vao);
    }
    ~Impl() { glDeleteVertexArrays(1, &vao); }
};

SegmentTracer::SegmentTracer(const GridScene& gs, const TextureLimits& limits, const SegmentTracerOptions& options)
    : impl_(std::make_unique<Impl>(gs, limits, options)) {}

SegmentTracer::~SegmentTracer() = default;

double SegmentTracer::last_ms() const { return impl_->ms; }

bool SegmentTracer::uses_prepass() const { return impl_->prepass; }

const WalkVariant& SegmentTracer::walk() const { return impl_->walk; }

const std::vector<glm::uvec2>& SegmentTracer::last_counters() const { return impl_->last_counters; }

std::vector<glm::uvec2> SegmentTracer::last_group_counters() const {
    static_assert(kSimdGroup * 2 == kBlock * kBlock, "a group is one 4x2 half of a block");
    const std::vector<glm::uvec2>& k = impl_->last_counters;
    std::vector<glm::uvec2> most(k.size());
    for (std::size_t g = 0; g < k.size(); g += kSimdGroup) {
        const std::size_t end = std::min(k.size(), g + kSimdGroup);
        glm::uvec2 m(0);
        for (std::size_t i = g; i < end; ++i) m = glm::max(m, k[i]);
        std::fill(most.begin() + static_cast<std::ptrdiff_t>(g), most.begin() + static_cast<std::ptrdiff_t>(end), m);
    }
    return most;
}

int SegmentTracer::last_resume_passes() const { return impl_->last_resume; }

int SegmentTracer::max_resume_passes() const { return impl_->resume.max_passes(); }

std::vector<uint8_t> SegmentTracer::trace(const std::vector<ShadowRay>& rays) {
    Impl& m = *impl_;
    if (rays.empty()) return {};
    const int columns = 1024;
    const std::size_t per_row_of_blocks = static_cast<std::size_t>(columns) * kBlock;
    const int rows = static_cast<int>((rays.size() + per_row_of_blocks - 1) / per_row_of_blocks) * kBlock;
    GLint max_texels = 0, max_size = 0;
    glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &max_texels);
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
    const std::size_t one_pass = std::min(static_cast<std::size_t>(max_texels) / 2,
                                          static_cast<std::size_t>(max_size / kBlock) * per_row_of_blocks);
    if (rays.size() > one_pass)
        throw std::runtime_error(fmt::format("tracing segments: {} segments exceed the {} one pass can hold "
                                             "(texture buffer {} texels, targets {} rows)",
                                             rays.size(), one_pass, max_texels, max_size));
    // Segment i: texels 2i (origin, exclude id as int bits) and 2i + 1 (direction, t_max).
    std::vector<float> texels(rays.size() * 8);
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
    // A texture buffer: the cheapest fetch on llvmpipe (docs/design.md §8), so the pass times the
    // walk.
    GLuint buffer = 0, input = 0;
    glGenBuffers(1, &buffer);
    glBindBuffer(GL_TEXTURE_BUFFER, buffer);
    glBufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(texels.size() * sizeof(float)), texels.data(), GL_STATIC_DRAW);
    glGenTextures(1, &input);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_BUFFER, input);
    glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, buffer);
    if (!m.out || m.out->width() != columns || m.out->height() != rows) {
        std::vector<GLenum> formats{GL_R8UI};
        if (m.counters) formats.push_back(GL_RG32UI);
        m.out.emplace(columns, rows, formats, false, m.prepass || m.resume.active());
    }
    const Framebuffer& out = *m.out;
    out.bind();
    for (const ShaderProgram* p : std::initializer_list<const ShaderProgram*>{&m.classify, &m.program, &m.resume.program()}) {
        if ((p == &m.classify && !m.prepass) || (p == &m.resume.program() && !m.resume.active())) continue;
        p->use();
        p->set("u_segments", 0);
        p->set("u_columns", columns);
        p->set("u_count", static_cast<int>(rays.size()));
        p->set("gs_grid_origin", m.coarse.origin);
        p->set("gs_grid_cell_size", m.coarse.cell_size);
        p->set("gs_grid_res", m.coarse.resolution);
        m.textures.bind(*p, 4);
        if (m.resume.active()) set_resume_uniforms(*p);
    }
    glBindVertexArray(m.vao);
    // Wall time between two glFinish calls, as Embree's traces are timed: llvmpipe's timer query
    // undercounts passes whose shader is trivial or that share a scene with earlier commands
    // (it restarts per tile, so such a pass reads near 0), and on llvmpipe the GPU is the CPU, so
    // the wall clock is its time.
    glFinish();
    const auto start = std::chrono::steady_clock::now();
    // The pre-pass answers the segments that need no walk; the tracing pass traces the rest.
    if (m.prepass) draw_prepass(out, m.classify);
    m.program.use();
    m.resume.before_trace(out);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    m.last_resume = m.resume.draw(out, m.prepass);
    if (m.prepass) end_prepass();
    glFinish();
    m.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    // read_color returns row 0 = top; segments were laid out with row 0 = bottom (gl_FragCoord).
    const std::vector<uint8_t> top_first = out.read_color<uint8_t>(0);
    const std::vector<uint32_t> cost = m.counters ? out.read_color<uint32_t>(1) : std::vector<uint32_t>{};
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteTextures(1, &input);
    glDeleteBuffers(1, &buffer);
    gl_check("tracing segments");
    std::vector<uint8_t> result(rays.size());
    m.last_counters.assign(m.counters ? rays.size() : 0, glm::uvec2(0));
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const glm::ivec2 p = segment_pixel(i, columns);
        const std::size_t px = (static_cast<std::size_t>(rows) - 1 - p.y) * columns + p.x;
        result[i] = top_first[px];
        if (m.counters) m.last_counters[i] = glm::uvec2(cost[2 * px], cost[2 * px + 1]);
    }
    return result;
}

}  // namespace gridshadow
