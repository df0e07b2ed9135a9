#include "resume_passes.hpp"

#include <glad/gl.h>

#include <algorithm>
#include <utility>

#include <fmt/format.h>

#include "embedded_shaders.hpp"
#include "framebuffer.hpp"
#include "gl_check.hpp"
#include "loop_cap.hpp"
#include "scene_packing.hpp"
#include "shader_loader.hpp"

namespace gridshadow {

std::string resume_refusal(int passes_needed, int loop_cap, int gl_version) {
    if (passes_needed == 0 || gl_version >= 45) return {};
    return fmt::format("this driver ends shader loops after {} iterations and this grid's walks can get that long, "
                       "but resuming cut walks needs OpenGL 4.5 (image load/store, atomic counters) and the context is "
                       "{}.{}: cut walks would be holes. Use a smaller --budget or --uniform-res, or a GL 4.5 context",
                       loop_cap, gl_version / 10, gl_version % 10);
}

void set_resume_uniforms(const ShaderProgram& program) { program.set("u_resume_state", kResumeImageUnit); }

ResumePasses ResumePasses::build(const std::string& label, const std::string& main, const std::string& defines,
                                 const std::optional<std::filesystem::path>& shader_dir, std::size_t code,
                                 std::optional<std::size_t> cost, int max_passes) {
    if (max_passes == 0) return {};
    auto load = [&](std::vector<std::string> names) {
        return load_shader_sources(shaders::embedded_file, names, shader_dir);
    };
    return ResumePasses(ShaderProgram(ProgramSources{label + " (resume pass)", load({"fullscreen.vert"}),
                                                     load(trace_shader_files(main)), {},
                                                     defines + "#define GS_RESUME_PASS 1\n"}),
                        ShaderProgram(ProgramSources{"resume mark", load({"fullscreen.vert"}),
                                                     load({"version.glsl", "resume_mark.frag"}), {}, defines}),
                        code, cost, max_passes);
}

ResumePasses::ResumePasses(ShaderProgram resume, ShaderProgram mark, std::size_t code, std::optional<std::size_t> cost,
                           int max_passes)
    : resume_(std::move(resume)), mark_(std::move(mark)), code_(code), cost_(cost), max_passes_(max_passes) {
    if (!active()) return;
    glGenBuffers(1, &counter_);
    glBindBuffer(GL_ATOMIC_COUNTER_BUFFER, counter_);
    const GLuint zero = 0;
    glBufferData(GL_ATOMIC_COUNTER_BUFFER, sizeof zero, &zero, GL_DYNAMIC_READ);
    glGenQueries(1, &query_);
    glGenQueries(1, &count_query_);
    mark_.set("u_code_in", kResumeTextureUnit);
    resume_.set("u_cost_in", kResumeTextureUnit + 1);
    set_resume_uniforms(resume_);
    gl_check("creating the resume passes");
}

ResumePasses::ResumePasses(ResumePasses&& o) noexcept
    : resume_(std::move(o.resume_)), mark_(std::move(o.mark_)), code_(o.code_), cost_(o.cost_),
      max_passes_(std::exchange(o.max_passes_, 0)), counter_(std::exchange(o.counter_, 0u)),
      query_(std::exchange(o.query_, 0u)), count_query_(std::exchange(o.count_query_, 0u)),
      state_(std::exchange(o.state_, 0u)), state_width_(o.state_width_),
      state_height_(o.state_height_) {}

ResumePasses& ResumePasses::operator=(ResumePasses&& o) noexcept {
    if (this != &o) {
        release();
        resume_ = std::move(o.resume_);
        mark_ = std::move(o.mark_);
        code_ = o.code_;
        cost_ = o.cost_;
        max_passes_ = std::exchange(o.max_passes_, 0);
        counter_ = std::exchange(o.counter_, 0u);
        query_ = std::exchange(o.query_, 0u);
        count_query_ = std::exchange(o.count_query_, 0u);
        state_ = std::exchange(o.state_, 0u);
        state_width_ = o.state_width_;
        state_height_ = o.state_height_;
    }
    return *this;
}

ResumePasses::~ResumePasses() { release(); }

void ResumePasses::release() noexcept {
    if (counter_) glDeleteBuffers(1, &counter_);
    if (query_) glDeleteQueries(1, &query_);
    if (count_query_) glDeleteQueries(1, &count_query_);
    if (state_) glDeleteTextures(1, &state_);
    counter_ = query_ = count_query_ = state_ = 0;
}

void ResumePasses::before_trace(const Framebuffer& target) {
    if (!active()) return;
    if (state_ == 0 || state_width_ != target.width() || state_height_ != target.height()) {
        if (state_) glDeleteTextures(1, &state_);
        glGenTextures(1, &state_);
        // On a unit of its own: the caller's units (the G-buffer's on 0) stay as they are.
        glActiveTexture(GL_TEXTURE0 + kResumeTextureUnit);
        glBindTexture(GL_TEXTURE_2D, state_);
        glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32UI, target.width(), target.height());
        glBindTexture(GL_TEXTURE_2D, 0);
        glActiveTexture(GL_TEXTURE0);
        state_width_ = target.width();
        state_height_ = target.height();
    }
    // Never cleared: a texel is read only where the same frame's pass stored it (answer code 3).
    glBindImageTexture(kResumeImageUnit, state_, 0, GL_FALSE, 0, GL_READ_WRITE, GL_RGBA32UI);
    const GLuint zero = 0;
    glBindBufferBase(GL_ATOMIC_COUNTER_BUFFER, kCutCounterBinding, counter_);
    glBufferSubData(GL_ATOMIC_COUNTER_BUFFER, 0, sizeof zero, &zero);
}

unsigned ResumePasses::mark(int stencil, bool raise, unsigned query_target, unsigned query) const {
    glTextureBarrier();
    glStencilFunc(GL_EQUAL, stencil, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, raise ? GL_INCR : GL_KEEP);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    mark_.use();
    glBeginQuery(query_target, query);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glEndQuery(query_target);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    GLuint passed = 0;
    glGetQueryObjectuiv(query, GL_QUERY_RESULT, &passed);
    return passed;
}

int ResumePasses::draw(const Framebuffer& target, bool traced_marked) const {
    unfinished_ = 0;
    if (!active()) return 0;
    GLuint cuts = 0;
    glMemoryBarrier(GL_ATOMIC_COUNTER_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
    glBindBuffer(GL_ATOMIC_COUNTER_BUFFER, counter_);
    glGetBufferSubData(GL_ATOMIC_COUNTER_BUFFER, 0, sizeof cuts, &cuts);
    if (cuts == 0) return 0;
    glActiveTexture(GL_TEXTURE0 + kResumeTextureUnit);
    glBindTexture(GL_TEXTURE_2D, target.color_texture(code_));
    if (cost_) {
        glActiveTexture(GL_TEXTURE0 + kResumeTextureUnit + 1);
        glBindTexture(GL_TEXTURE_2D, target.color_texture(*cost_));
    }
    glActiveTexture(GL_TEXTURE0);
    if (!traced_marked) target.clear_stencil(1);
    glEnable(GL_STENCIL_TEST);
    glStencilMask(0xFF);
    int drawn = 0, r = 1;
    bool finished = false;
    // Round r: the pixels still in play have stencil r; the mark pass raises the cut ones to
    // r + 1 and counts them (reading the count waits for the pass: on llvmpipe, the one driver
    // with a cap, every pass is waited for anyway), the resume pass runs on stencil r + 1.
    for (; drawn < std::min(max_passes_, kMaxResumePasses); ++r) {
        if (mark(r, true, GL_ANY_SAMPLES_PASSED, query_) == 0) {
            finished = true;
            break;
        }
        glStencilFunc(GL_EQUAL, r + 1, 0xFF);
        glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
        resume_.use();
        glDrawArrays(GL_TRIANGLES, 0, 3);
        glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
        ++drawn;
    }
    // Out of passes: the pixels still cut (stencil r, code 3) counted, for the HUD and JSON.
    if (!finished) unfinished_ = mark(r, false, GL_SAMPLES_PASSED, count_query_);
    glStencilFunc(GL_EQUAL, 1, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    if (!traced_marked) glDisable(GL_STENCIL_TEST);
    gl_check("drawing resume passes");
    return drawn;
}

}  // namespace gridshadow
