#include <gridshadow/shadow_mask.hpp>

#include <glad/gl.h>

#include <algorithm>
#include <array>
#include <initializer_list>
#include <cmath>
#include <stdexcept>

#include <gridshadow/shadow_grid.hpp>

#include <fmt/format.h>

#include "embedded_shaders.hpp"
#include "gl_check.hpp"
#include "gl_loader.hpp"
#include "resume_passes.hpp"
#include "scene_textures.hpp"
#include "shader_loader.hpp"
#include "shader_program.hpp"
#include "shadow_renderer.hpp"

namespace gridshadow {

namespace {

// Image load/store, atomic counters and texture barriers (the resume passes), glGetTexImage.
constexpr int kMinGlVersion = 45;
// Units the renderer's passes bind (G-buffer inputs, shadow map, the scene's four arrays).
constexpr int kUnitsUsed = 8;

// The caller's state the passes change, put back after the frame.
class SavedState {
public:
    SavedState() {
        glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw_fbo_);
        glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read_fbo_);
        glGetIntegerv(GL_VIEWPORT, viewport_.data());
        glGetIntegerv(GL_CURRENT_PROGRAM, &program_);
        glGetIntegerv(GL_VERTEX_ARRAY_BINDING, &vao_);
        glGetIntegerv(GL_ACTIVE_TEXTURE, &active_);
        for (int u = 0; u < kUnitsUsed; ++u) {
            glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + u));
            for (std::size_t t = 0; t < kTargets.size(); ++t) glGetIntegerv(kBindings[t], &textures_[u][t]);
        }
        for (std::size_t c = 0; c < kCaps.size(); ++c) caps_[c] = glIsEnabled(kCaps[c]);
        for (std::size_t i = 0; i < kStencil.size(); ++i) glGetIntegerv(kStencil[i], &stencil_[i]);
        glGetIntegerv(GL_DEPTH_FUNC, &depth_func_);
        glGetBooleanv(GL_DEPTH_WRITEMASK, &depth_mask_);
        glGetBooleanv(GL_COLOR_WRITEMASK, color_mask_.data());
        // What the resume passes bind (resume_passes.hpp): image unit 0, atomic counter binding 0.
        glGetIntegeri_v(GL_IMAGE_BINDING_NAME, kResumeImageUnit, &image_.name);
        glGetIntegeri_v(GL_IMAGE_BINDING_LEVEL, kResumeImageUnit, &image_.level);
        glGetIntegeri_v(GL_IMAGE_BINDING_LAYERED, kResumeImageUnit, &image_.layered);
        glGetIntegeri_v(GL_IMAGE_BINDING_LAYER, kResumeImageUnit, &image_.layer);
        glGetIntegeri_v(GL_IMAGE_BINDING_ACCESS, kResumeImageUnit, &image_.access);
        glGetIntegeri_v(GL_IMAGE_BINDING_FORMAT, kResumeImageUnit, &image_.format);
        glGetIntegeri_v(GL_ATOMIC_COUNTER_BUFFER_BINDING, kCutCounterBinding, &counter_.name);
        glGetInteger64i_v(GL_ATOMIC_COUNTER_BUFFER_START, kCutCounterBinding, &counter_.start);
        glGetInteger64i_v(GL_ATOMIC_COUNTER_BUFFER_SIZE, kCutCounterBinding, &counter_.size);
        glGetIntegerv(GL_ATOMIC_COUNTER_BUFFER_BINDING, &counter_.generic);
    }
    // A name saved here may have been deleted meanwhile (a program flagged for deletion while
    // current is freed once another is used): such a binding is restored as 0, not as an error.
    ~SavedState() {
        for (int u = 0; u < kUnitsUsed; ++u) {
            glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + u));
            for (std::size_t t = 0; t < kTargets.size(); ++t)
                glBindTexture(kTargets[t], alive(glIsTexture, textures_[u][t]));
        }
        glActiveTexture(static_cast<GLenum>(active_));
        for (std::size_t c = 0; c < kCaps.size(); ++c) (caps_[c] ? glEnable : glDisable)(kCaps[c]);
        glStencilFunc(static_cast<GLenum>(stencil_[0]), stencil_[1], static_cast<GLuint>(stencil_[2]));
        glStencilOp(static_cast<GLenum>(stencil_[3]), static_cast<GLenum>(stencil_[4]), static_cast<GLenum>(stencil_[5]));
        glStencilMask(static_cast<GLuint>(stencil_[6]));
        glDepthFunc(static_cast<GLenum>(depth_func_));
        glDepthMask(depth_mask_);
        glColorMask(color_mask_[0], color_mask_[1], color_mask_[2], color_mask_[3]);
        glBindImageTexture(kResumeImageUnit, alive(glIsTexture, image_.name), image_.level,
                           static_cast<GLboolean>(image_.layered), image_.layer, static_cast<GLenum>(image_.access),
                           static_cast<GLenum>(image_.format == 0 ? GL_R8 : image_.format));
        const GLuint counter = alive(glIsBuffer, counter_.name);
        if (counter != 0 && counter_.size > 0)
            glBindBufferRange(GL_ATOMIC_COUNTER_BUFFER, kCutCounterBinding, counter, counter_.start, counter_.size);
        else
            glBindBufferBase(GL_ATOMIC_COUNTER_BUFFER, kCutCounterBinding, counter);
        glBindBuffer(GL_ATOMIC_COUNTER_BUFFER, alive(glIsBuffer, counter_.generic));
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, alive(glIsFramebuffer, draw_fbo_));
        glBindFramebuffer(GL_READ_FRAMEBUFFER, alive(glIsFramebuffer, read_fbo_));
        glViewport(viewport_[0], viewport_[1], viewport_[2], viewport_[3]);
        glUseProgram(alive(glIsProgram, program_));
        glBindVertexArray(alive(glIsVertexArray, vao_));
    }
    SavedState(const SavedState&) = delete;
    SavedState& operator=(const SavedState&) = delete;

private:
    template <class IsName>
    static GLuint alive(IsName is_name, GLint name) {
        return name != 0 && is_name(static_cast<GLuint>(name)) ? static_cast<GLuint>(name) : 0u;
    }
    static constexpr std::array<GLenum, 3> kTargets = {GL_TEXTURE_2D, GL_TEXTURE_BUFFER, GL_TEXTURE_2D_ARRAY};
    static constexpr std::array<GLenum, 3> kBindings = {GL_TEXTURE_BINDING_2D, GL_TEXTURE_BINDING_BUFFER,
                                                        GL_TEXTURE_BINDING_2D_ARRAY};
    static constexpr std::array<GLenum, 5> kCaps = {GL_DEPTH_TEST, GL_STENCIL_TEST, GL_BLEND, GL_SCISSOR_TEST, GL_CULL_FACE};
    // Front-face state, put back for both faces (the passes set both alike).
    static constexpr std::array<GLenum, 7> kStencil = {GL_STENCIL_FUNC, GL_STENCIL_REF, GL_STENCIL_VALUE_MASK,
                                                       GL_STENCIL_FAIL, GL_STENCIL_PASS_DEPTH_FAIL,
                                                       GL_STENCIL_PASS_DEPTH_PASS, GL_STENCIL_WRITEMASK};
    GLint draw_fbo_ = 0, read_fbo_ = 0, program_ = 0, vao_ = 0, active_ = GL_TEXTURE0;
    std::array<GLint, 4> viewport_{};
    std::array<std::array<GLint, 3>, kUnitsUsed> textures_{};
    std::array<GLboolean, 5> caps_{};
    std::array<GLint, 7> stencil_{};
    GLint depth_func_ = GL_LESS;
    GLboolean depth_mask_ = GL_TRUE;
    std::array<GLboolean, 4> color_mask_{};
    struct {
        GLint name = 0, level = 0, layered = 0, layer = 0, access = GL_READ_ONLY, format = GL_R8;
    } image_;
    struct {
        GLint name = 0, generic = 0;
        GLint64 start = 0, size = 0;
    } counter_;
};

// A caller's texture as MaskInputs promises it: a GL_TEXTURE_2D of the frame's size and of one of
// `formats`; otherwise one line naming the field and what it is instead.
void check_texture(unsigned texture, const char* what, int width, int height, std::initializer_list<GLenum> formats) {
    if (!glIsTexture(texture)) throw std::runtime_error(fmt::format("gridshadow: {} {} is not a texture", what, texture));
    GLint target = 0, w = 0, h = 0, format = 0;
    glGetTextureParameteriv(texture, GL_TEXTURE_TARGET, &target);
    if (target != GL_TEXTURE_2D) throw std::runtime_error(fmt::format("gridshadow: {} {} is not a GL_TEXTURE_2D", what, texture));
    glGetTextureLevelParameteriv(texture, 0, GL_TEXTURE_WIDTH, &w);
    glGetTextureLevelParameteriv(texture, 0, GL_TEXTURE_HEIGHT, &h);
    glGetTextureLevelParameteriv(texture, 0, GL_TEXTURE_INTERNAL_FORMAT, &format);
    if (w != width || h != height)
        throw std::runtime_error(fmt::format("gridshadow: {} is {}x{}, the frame {}x{}", what, w, h, width, height));
    if (std::find(formats.begin(), formats.end(), static_cast<GLenum>(format)) == formats.end())
        throw std::runtime_error(fmt::format("gridshadow: {} has internal format 0x{:04X}, not one the mask pass reads", what, format));
}

float depth_quantum(int bits) {
    if (bits < 0 || bits > 32) throw std::runtime_error("gridshadow: MaskInputs::depth_bits must be 0 or 1..32");
    return bits == 0 ? 0.0f : std::ldexp(1.0f, -bits);
}

}  // namespace

struct ShadowMask::Impl {
    ShadowGrid grid;
    std::unique_ptr<ShadowRenderer> renderer;
    ShaderProgram resolve;
    GLuint fbo = 0, vao = 0;
    // What the renderer was built for: a new size or a new kind of input rebuilds it.
    int width = 0, height = 0;
    bool ids = false, normals = false;

    explicit Impl(const ShadowGrid& g) : grid(g) {
        auto load = [](std::vector<std::string> names) {
            return load_shader_sources(shaders::embedded_file, names, std::nullopt);
        };
        resolve = ShaderProgram(ProgramSources{"mask resolve", load({"fullscreen.vert"}),
                                               load({"version.glsl", "mask_resolve.frag"}), {}, ""});
        glGenFramebuffers(1, &fbo);
        glGenVertexArrays(1, &vao);
    }
    ~Impl() {
        glDeleteFramebuffers(1, &fbo);
        glDeleteVertexArrays(1, &vao);
    }
};

ShadowMask::ShadowMask(const ShadowGrid& grid, const GetProcAddress& get_proc_address) {
    load_gl_entry_points(get_proc_address, kMinGlVersion);
    const SavedState keep;
    impl_ = std::make_unique<Impl>(grid);
    gl_check("creating the shadow mask pass");
}

ShadowMask::~ShadowMask() = default;
ShadowMask::ShadowMask(ShadowMask&&) noexcept = default;
ShadowMask& ShadowMask::operator=(ShadowMask&&) noexcept = default;

void ShadowMask::render(const MaskInputs& in, const Light& light, unsigned mask_texture) {
    Impl& m = *impl_;
    if (in.width <= 0 || in.height <= 0) throw std::runtime_error("gridshadow: MaskInputs needs a positive size");
    if (in.triangle_texture == 0 && in.depth_texture == 0)
        throw std::runtime_error("gridshadow: MaskInputs needs a triangle id texture or a depth texture");
    if (mask_texture == 0) throw std::runtime_error("gridshadow: no mask texture to write");
    if (light.is_area())
        throw std::runtime_error(fmt::format("gridshadow: a {} light's soft shadows are ShadowRenderer's; the mask pass takes a "
                                             "point or directional light",
                                             light_shape_name(light)));
    if (in.triangle_texture) check_texture(in.triangle_texture, "MaskInputs::triangle_texture", in.width, in.height, {GL_R32I});
    if (!in.triangle_texture) {
        check_texture(in.depth_texture, "MaskInputs::depth_texture", in.width, in.height,
                      {GL_DEPTH_COMPONENT16, GL_DEPTH_COMPONENT24, GL_DEPTH_COMPONENT32, GL_DEPTH_COMPONENT32F,
                       GL_DEPTH24_STENCIL8, GL_DEPTH32F_STENCIL8});
        if (in.normal_texture)
            check_texture(in.normal_texture, "MaskInputs::normal_texture", in.width, in.height,
                          {GL_RGB16F, GL_RGBA16F, GL_RGB32F, GL_RGBA32F});
    }
    check_texture(mask_texture, "the mask texture", in.width, in.height, {GL_R8});
    const SavedState keep;
    ExternalFrame frame{in.world_from_clip, in.triangle_texture, in.depth_texture,
                        in.triangle_texture ? 0u : in.normal_texture, depth_quantum(in.depth_bits), in.rays};
    const bool ids = in.triangle_texture != 0, normals = !ids && in.normal_texture != 0;
    if (!m.renderer || m.width != in.width || m.height != in.height || m.ids != ids || m.normals != normals) {
        RenderSettings s;
        s.width = in.width;
        s.height = in.height;
        s.light = light;
        RenderHooks hooks;
        hooks.external = frame;
        m.renderer = std::make_unique<ShadowRenderer>(m.grid.data(), query_texture_limits(), s, &hooks);
        m.width = in.width;
        m.height = in.height;
        m.ids = ids;
        m.normals = normals;
    }
    m.renderer->set_external(frame, light);
    (void)m.renderer->render(false);
    glBindFramebuffer(GL_FRAMEBUFFER, m.fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, mask_texture, 0);
    const GLenum buffer = GL_COLOR_ATTACHMENT0;
    glDrawBuffers(1, &buffer);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw std::runtime_error("gridshadow: the mask texture cannot be rendered to (an R8 GL_TEXTURE_2D?)");
    glViewport(0, 0, in.width, in.height);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_STENCIL_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_SCISSOR_TEST);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, m.renderer->shadow_texture());
    m.resolve.use();
    m.resolve.set("u_code", 0);
    glBindVertexArray(m.vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, 0, 0);
    gl_check("rendering the shadow mask");
}

int ShadowMask::last_resume_passes() const { return impl_->renderer ? impl_->renderer->last_resume_passes() : 0; }

unsigned ShadowMask::last_unfinished_pixels() const {
    return impl_->renderer ? impl_->renderer->last_unfinished_pixels() : 0u;
}

const ShadowRenderer& ShadowMask::renderer() const {
    if (!impl_->renderer) throw std::logic_error("ShadowMask::renderer: nothing rendered yet");
    return *impl_->renderer;
}

}  // namespace gridshadow
