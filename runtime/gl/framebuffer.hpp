#pragma once
#include <glad/gl.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace gridshadow {

/// An offscreen render target: color textures of the given internal formats (attachment i is
/// GL_COLOR_ATTACHMENTi, fragment output location i) plus an optional GL_DEPTH_COMPONENT32F
/// depth texture. Textures use nearest filtering so they can be texelFetch'ed afterwards.
/// Move-only; deletes its GL objects. Requires a current context.
///
/// Supported color formats: GL_R8, GL_RG8, GL_RGBA8, GL_R16F, GL_RG16F, GL_RGBA16F, GL_R32F,
/// GL_RG32F, GL_RGBA32F, GL_R8UI, GL_RG8UI, GL_RGBA8UI, GL_R16UI, GL_RG16UI, GL_RGBA16UI, GL_R32UI,
/// GL_RG32UI, GL_RGBA32UI, GL_R8I, GL_RG8I, GL_RGBA8I, GL_R16I, GL_RG16I, GL_RGBA16I, GL_R32I,
/// GL_RG32I, GL_RGBA32I.
///
/// With `with_stencil`, an 8-bit stencil buffer too (depth and stencil share one
/// GL_DEPTH32F_STENCIL8 texture, or a GL_DEPTH24_STENCIL8 renderbuffer without depth): passes
/// use it to leave pixels out of a later, expensive pass (llvmpipe skips a group of pixels whose
/// early stencil test fails before running the fragment shader).
class Framebuffer {
public:
    /// `width` x `height` pixels. Throws std::invalid_argument for an unsupported format or
    /// size, std::runtime_error if GL reports the framebuffer incomplete.
    Framebuffer(int width, int height, const std::vector<GLenum>& color_formats,
                bool with_depth = true, bool with_stencil = false);
    Framebuffer(Framebuffer&& other) noexcept;
    Framebuffer& operator=(Framebuffer&& other) noexcept;
    Framebuffer(const Framebuffer&) = delete;
    Framebuffer& operator=(const Framebuffer&) = delete;
    ~Framebuffer();

    /// Binds for drawing and reading, enables all color attachments and sets the viewport to
    /// the whole framebuffer.
    void bind() const;

    /// Clears every color attachment to zero and depth to 1 (binds the framebuffer).
    void clear() const;
    /// Clears the depth buffer alone to `value` (binds the framebuffer): a pass that writes every
    /// pixel it reads back needs no colour clear, which on llvmpipe costs a pass of its own.
    /// Throws std::logic_error without depth.
    void clear_depth(float value) const;
    /// Draws to the attachments whose entry is true and discards the fragment outputs of the
    /// others (GL_NONE draw buffers: nothing is stored for them) until the next clear, which
    /// enables them all again (GL indexes colour clears by draw buffer); one entry per
    /// attachment, else std::invalid_argument. bind() does not reset it.
    void set_draw_buffers(const std::vector<bool>& enabled) const;
    /// Clears the stencil buffer to `value` (binds the framebuffer). Throws std::logic_error
    /// without one.
    void clear_stencil(int value) const;
    /// Clears color attachment `index` of a float/normalized format (binds the framebuffer).
    void clear_color(std::size_t index, const glm::vec4& value) const;
    /// Clears color attachment `index` of an unsigned integer format (binds the framebuffer).
    void clear_color(std::size_t index, const glm::uvec4& value) const;
    /// Clears color attachment `index` of a signed integer format (binds the framebuffer).
    void clear_color(std::size_t index, const glm::ivec4& value) const;

    /// Pixels of color attachment `index`: height rows, ROW 0 = TOP (GL returns bottom-up; this
    /// flips), width pixels per row, components(index) values per pixel. T must match the
    /// format: std::uint8_t for 8-bit normalized or 8-bit unsigned formats, std::uint32_t for
    /// unsigned integer formats, std::int32_t for signed integer formats, float for float and
    /// normalized formats (normalized values come back in [0, 1]). Throws std::invalid_argument
    /// otherwise. Integers are read through GL_RGBA_INTEGER, which every driver supports.
    template <class T>
    [[nodiscard]] std::vector<T> read_color(std::size_t index) const;

    /// Depth values in [0, 1], height rows, row 0 = top. Throws std::logic_error without depth.
    [[nodiscard]] std::vector<float> read_depth() const;

    [[nodiscard]] GLuint id() const { return framebuffer_; }
    [[nodiscard]] int width() const { return width_; }
    [[nodiscard]] int height() const { return height_; }
    [[nodiscard]] std::size_t color_count() const { return colors_.size(); }
    /// The texture behind color attachment `index` (GL_TEXTURE_2D).
    [[nodiscard]] GLuint color_texture(std::size_t index) const { return colors_.at(index); }
    /// The internal format of color attachment `index`.
    [[nodiscard]] GLenum color_format(std::size_t index) const { return formats_.at(index); }
    /// Values per pixel of color attachment `index`: 1, 2 or 4.
    [[nodiscard]] int components(std::size_t index) const;
    /// The depth texture, or 0 without depth.
    [[nodiscard]] GLuint depth_texture() const { return depth_; }
    [[nodiscard]] bool has_stencil() const { return stencil_in_depth_ || stencil_ != 0; }

private:
    void release() noexcept;
    void enable_all_draw_buffers() const;

    int width_ = 0;
    int height_ = 0;
    GLuint framebuffer_ = 0;
    std::vector<GLuint> colors_;
    std::vector<GLenum> formats_;
    GLuint depth_ = 0;
    GLuint stencil_ = 0;  // the stencil renderbuffer of a framebuffer without depth
    bool stencil_in_depth_ = false;
};

extern template std::vector<std::uint8_t> Framebuffer::read_color<std::uint8_t>(std::size_t) const;
extern template std::vector<std::uint32_t> Framebuffer::read_color<std::uint32_t>(
    std::size_t) const;
extern template std::vector<std::int32_t> Framebuffer::read_color<std::int32_t>(
    std::size_t) const;
extern template std::vector<float> Framebuffer::read_color<float>(std::size_t) const;

}  // namespace gridshadow
