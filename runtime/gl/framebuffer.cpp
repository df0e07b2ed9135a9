#include "framebuffer.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include <fmt/format.h>

#include "gl_check.hpp"

namespace gridshadow {
namespace {

enum class Kind { unorm, floating, unsigned_int, signed_int };

struct FormatInfo {
    GLenum internal_format;
    int components;
    Kind kind;
    int bits;  // per component
};

constexpr std::array<FormatInfo, 27> formats = {{
    {GL_R8, 1, Kind::unorm, 8},
    {GL_RG8, 2, Kind::unorm, 8},
    {GL_RGBA8, 4, Kind::unorm, 8},
    {GL_R16F, 1, Kind::floating, 16},
    {GL_RG16F, 2, Kind::floating, 16},
    {GL_RGBA16F, 4, Kind::floating, 16},
    {GL_R32F, 1, Kind::floating, 32},
    {GL_RG32F, 2, Kind::floating, 32},
    {GL_RGBA32F, 4, Kind::floating, 32},
    {GL_R8UI, 1, Kind::unsigned_int, 8},
    {GL_RG8UI, 2, Kind::unsigned_int, 8},
    {GL_RGBA8UI, 4, Kind::unsigned_int, 8},
    {GL_R16UI, 1, Kind::unsigned_int, 16},
    {GL_RG16UI, 2, Kind::unsigned_int, 16},
    {GL_RGBA16UI, 4, Kind::unsigned_int, 16},
    {GL_R32UI, 1, Kind::unsigned_int, 32},
    {GL_RG32UI, 2, Kind::unsigned_int, 32},
    {GL_RGBA32UI, 4, Kind::unsigned_int, 32},
    {GL_R8I, 1, Kind::signed_int, 8},
    {GL_RG8I, 2, Kind::signed_int, 8},
    {GL_RGBA8I, 4, Kind::signed_int, 8},
    {GL_R16I, 1, Kind::signed_int, 16},
    {GL_RG16I, 2, Kind::signed_int, 16},
    {GL_RGBA16I, 4, Kind::signed_int, 16},
    {GL_R32I, 1, Kind::signed_int, 32},
    {GL_RG32I, 2, Kind::signed_int, 32},
    {GL_RGBA32I, 4, Kind::signed_int, 32},
}};

const FormatInfo* find_format(GLenum internal_format) {
    for (const FormatInfo& info : formats)
        if (info.internal_format == internal_format) return &info;
    return nullptr;
}

const FormatInfo& format_info(GLenum internal_format) {
    const FormatInfo* info = find_format(internal_format);
    if (info == nullptr) throw std::logic_error("framebuffer format table out of sync");
    return *info;
}

/// Pixel-transfer format and type for an upload of nothing (glTexImage2D with null data still
/// checks that they fit the internal format).
std::pair<GLenum, GLenum> transfer_format(const FormatInfo& info) {
    const bool integer = info.kind == Kind::unsigned_int || info.kind == Kind::signed_int;
    const GLenum base = info.components == 1   ? (integer ? GL_RED_INTEGER : GL_RED)
                        : info.components == 2 ? (integer ? GL_RG_INTEGER : GL_RG)
                                               : (integer ? GL_RGBA_INTEGER : GL_RGBA);
    switch (info.kind) {
        case Kind::unorm: return {base, GL_UNSIGNED_BYTE};
        case Kind::floating: return {base, GL_FLOAT};
        case Kind::unsigned_int: return {base, GL_UNSIGNED_INT};
        case Kind::signed_int: return {base, GL_INT};
    }
    return {base, GL_UNSIGNED_BYTE};
}

const char* framebuffer_status_name(GLenum status) {
    switch (status) {
        case GL_FRAMEBUFFER_UNDEFINED: return "GL_FRAMEBUFFER_UNDEFINED";
        case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT: return "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT";
        case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT:
            return "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT";
        case GL_FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER: return "GL_FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER";
        case GL_FRAMEBUFFER_INCOMPLETE_READ_BUFFER: return "GL_FRAMEBUFFER_INCOMPLETE_READ_BUFFER";
        case GL_FRAMEBUFFER_UNSUPPORTED: return "GL_FRAMEBUFFER_UNSUPPORTED";
        case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE: return "GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE";
        case GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS:
            return "GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS";
        default: return "unknown status";
    }
}

/// Restores the read framebuffer binding on scope exit, so read-back does not disturb the
/// caller's framebuffer state.
class ReadFramebufferScope {
public:
    explicit ReadFramebufferScope(GLuint framebuffer) {
        glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &previous_);
        glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
    }
    ReadFramebufferScope(const ReadFramebufferScope&) = delete;
    ReadFramebufferScope& operator=(const ReadFramebufferScope&) = delete;
    ~ReadFramebufferScope() {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(previous_));
    }

private:
    GLint previous_ = 0;
};

/// Reverses row order: GL's row 0 is the bottom image row.
template <class T>
std::vector<T> flip_rows(const std::vector<T>& bottom_up, std::size_t row_values,
                         std::size_t rows) {
    std::vector<T> top_down(bottom_up.size());
    for (std::size_t row = 0; row < rows; ++row)
        std::copy_n(bottom_up.begin() + static_cast<std::ptrdiff_t>((rows - 1 - row) * row_values),
                    row_values, top_down.begin() + static_cast<std::ptrdiff_t>(row * row_values));
    return top_down;
}

}  // namespace

Framebuffer::Framebuffer(int width, int height, const std::vector<GLenum>& color_formats,
                         bool with_depth, bool with_stencil)
    : width_(width), height_(height), formats_(color_formats) {
    if (width <= 0 || height <= 0)
        throw std::invalid_argument(fmt::format("framebuffer size {}x{} must be positive", width,
                                                height));
    GLint max_attachments = 0;
    GLint max_draw_buffers = 0;
    glGetIntegerv(GL_MAX_COLOR_ATTACHMENTS, &max_attachments);
    glGetIntegerv(GL_MAX_DRAW_BUFFERS, &max_draw_buffers);
    const auto max_colors = static_cast<std::size_t>(std::min(max_attachments, max_draw_buffers));
    if (color_formats.size() > max_colors)
        throw std::invalid_argument(fmt::format("{} color attachments requested, GL allows {}",
                                                color_formats.size(), max_colors));
    for (const GLenum format : color_formats)
        if (find_format(format) == nullptr)
            throw std::invalid_argument(
                fmt::format("unsupported framebuffer color format 0x{:04x}", format));

    GLint previous_draw = 0;
    GLint previous_read = 0;
    GLint previous_texture = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previous_draw);
    glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &previous_read);
    glGetIntegerv(GL_TEXTURE_BINDING_2D, &previous_texture);

    glGenFramebuffers(1, &framebuffer_);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    auto make_texture = [&](GLenum internal_format, GLenum format, GLenum type) {
        GLuint texture = 0;
        glGenTextures(1, &texture);
        glBindTexture(GL_TEXTURE_2D, texture);
        glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internal_format), width, height, 0,
                     format, type, nullptr);
        // Nearest, single level: integer textures are incomplete with any other filter.
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        return texture;
    };
    for (std::size_t i = 0; i < color_formats.size(); ++i) {
        const auto [format, type] = transfer_format(format_info(color_formats[i]));
        colors_.push_back(make_texture(color_formats[i], format, type));
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(i),
                               GL_TEXTURE_2D, colors_.back(), 0);
    }
    if (with_depth && with_stencil) {
        depth_ = make_texture(GL_DEPTH32F_STENCIL8, GL_DEPTH_STENCIL, GL_FLOAT_32_UNSIGNED_INT_24_8_REV);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_TEXTURE_2D, depth_, 0);
        stencil_in_depth_ = true;
    } else if (with_depth) {
        depth_ = make_texture(GL_DEPTH_COMPONENT32F, GL_DEPTH_COMPONENT, GL_FLOAT);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, depth_, 0);
    } else if (with_stencil) {
        glGenRenderbuffers(1, &stencil_);
        glBindRenderbuffer(GL_RENDERBUFFER, stencil_);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, width, height);
        glBindRenderbuffer(GL_RENDERBUFFER, 0);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, stencil_);
    }
    std::vector<GLenum> draw_buffers;
    for (std::size_t i = 0; i < colors_.size(); ++i)
        draw_buffers.push_back(GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(i));
    if (draw_buffers.empty()) {
        glDrawBuffer(GL_NONE);
        glReadBuffer(GL_NONE);
    } else {
        glDrawBuffers(static_cast<GLsizei>(draw_buffers.size()), draw_buffers.data());
    }
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);

    glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(previous_texture));
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(previous_draw));
    glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(previous_read));
    try {
        gl_check("create framebuffer");
        if (status != GL_FRAMEBUFFER_COMPLETE)
            throw std::runtime_error(fmt::format("framebuffer {}x{} with {} color attachments is "
                                                 "incomplete: {}",
                                                 width, height, colors_.size(),
                                                 framebuffer_status_name(status)));
    } catch (...) {
        release();
        throw;
    }
}

Framebuffer::Framebuffer(Framebuffer&& other) noexcept
    : width_(std::exchange(other.width_, 0)),
      height_(std::exchange(other.height_, 0)),
      framebuffer_(std::exchange(other.framebuffer_, 0)),
      colors_(std::move(other.colors_)),
      formats_(std::move(other.formats_)),
      depth_(std::exchange(other.depth_, 0)),
      stencil_(std::exchange(other.stencil_, 0)),
      stencil_in_depth_(std::exchange(other.stencil_in_depth_, false)) {
    other.colors_.clear();
    other.formats_.clear();
}

Framebuffer& Framebuffer::operator=(Framebuffer&& other) noexcept {
    if (this != &other) {
        release();
        width_ = std::exchange(other.width_, 0);
        height_ = std::exchange(other.height_, 0);
        framebuffer_ = std::exchange(other.framebuffer_, 0);
        colors_ = std::move(other.colors_);
        formats_ = std::move(other.formats_);
        depth_ = std::exchange(other.depth_, 0);
        stencil_ = std::exchange(other.stencil_, 0);
        stencil_in_depth_ = std::exchange(other.stencil_in_depth_, false);
        other.colors_.clear();
        other.formats_.clear();
    }
    return *this;
}

Framebuffer::~Framebuffer() { release(); }

void Framebuffer::release() noexcept {
    if (!colors_.empty()) glDeleteTextures(static_cast<GLsizei>(colors_.size()), colors_.data());
    if (depth_ != 0) glDeleteTextures(1, &depth_);
    if (stencil_ != 0) glDeleteRenderbuffers(1, &stencil_);
    if (framebuffer_ != 0) glDeleteFramebuffers(1, &framebuffer_);
    colors_.clear();
    depth_ = 0;
    stencil_ = 0;
    stencil_in_depth_ = false;
    framebuffer_ = 0;
}

void Framebuffer::bind() const {
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glViewport(0, 0, width_, height_);
}

int Framebuffer::components(std::size_t index) const {
    return format_info(formats_.at(index)).components;
}

void Framebuffer::clear() const {
    enable_all_draw_buffers();
    for (std::size_t i = 0; i < colors_.size(); ++i) {
        const auto buffer = static_cast<GLint>(i);
        switch (format_info(formats_[i]).kind) {
            case Kind::unorm:
            case Kind::floating: {
                const GLfloat zero[4] = {0, 0, 0, 0};
                glClearBufferfv(GL_COLOR, buffer, zero);
                break;
            }
            case Kind::unsigned_int: {
                const GLuint zero[4] = {0, 0, 0, 0};
                glClearBufferuiv(GL_COLOR, buffer, zero);
                break;
            }
            case Kind::signed_int: {
                const GLint zero[4] = {0, 0, 0, 0};
                glClearBufferiv(GL_COLOR, buffer, zero);
                break;
            }
        }
    }
    if (depth_ != 0) {
        const GLfloat one = 1.0f;
        glClearBufferfv(GL_DEPTH, 0, &one);
    }
    if (has_stencil()) clear_stencil(0);
}

void Framebuffer::clear_depth(float value) const {
    if (depth_ == 0) throw std::logic_error("framebuffer has no depth attachment");
    bind();
    glClearBufferfv(GL_DEPTH, 0, &value);
}

void Framebuffer::enable_all_draw_buffers() const {
    bind();
    if (!colors_.empty()) set_draw_buffers(std::vector<bool>(colors_.size(), true));
}

void Framebuffer::set_draw_buffers(const std::vector<bool>& enabled) const {
    if (enabled.size() != colors_.size())
        throw std::invalid_argument(fmt::format("set_draw_buffers: {} entries for {} color attachments",
                                                enabled.size(), colors_.size()));
    std::vector<GLenum> buffers;
    for (std::size_t i = 0; i < enabled.size(); ++i)
        buffers.push_back(enabled[i] ? GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(i) : GL_NONE);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glDrawBuffers(static_cast<GLsizei>(buffers.size()), buffers.data());
}

void Framebuffer::clear_stencil(int value) const {
    if (!has_stencil()) throw std::logic_error("framebuffer has no stencil attachment");
    bind();
    glClearBufferiv(GL_STENCIL, 0, &value);
}

void Framebuffer::clear_color(std::size_t index, const glm::vec4& value) const {
    const Kind kind = format_info(formats_.at(index)).kind;
    if (kind != Kind::unorm && kind != Kind::floating)
        throw std::invalid_argument("clear_color(vec4) needs a float or normalized attachment");
    enable_all_draw_buffers();
    glClearBufferfv(GL_COLOR, static_cast<GLint>(index), &value.x);
}

void Framebuffer::clear_color(std::size_t index, const glm::uvec4& value) const {
    if (format_info(formats_.at(index)).kind != Kind::unsigned_int)
        throw std::invalid_argument("clear_color(uvec4) needs an unsigned integer attachment");
    enable_all_draw_buffers();
    glClearBufferuiv(GL_COLOR, static_cast<GLint>(index), &value.x);
}

void Framebuffer::clear_color(std::size_t index, const glm::ivec4& value) const {
    if (format_info(formats_.at(index)).kind != Kind::signed_int)
        throw std::invalid_argument("clear_color(ivec4) needs a signed integer attachment");
    enable_all_draw_buffers();
    glClearBufferiv(GL_COLOR, static_cast<GLint>(index), &value.x);
}

template <class T>
std::vector<T> Framebuffer::read_color(std::size_t index) const {
    const FormatInfo& info = format_info(formats_.at(index));
    const auto pixels = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
    const auto components = static_cast<std::size_t>(info.components);
    // GL returns rows bottom-up and, in the guaranteed format/type pairs below, 4 values per
    // pixel; keep the format's components and put the top row first.
    auto narrow = [&](const auto& raw) {
        std::vector<T> out(pixels * components);
        const auto width = static_cast<std::size_t>(width_);
        const auto height = static_cast<std::size_t>(height_);
        for (std::size_t row = 0; row < height; ++row)
            for (std::size_t x = 0; x < width; ++x)
                for (std::size_t c = 0; c < components; ++c)
                    out[(row * width + x) * components + c] =
                        static_cast<T>(raw[((height - 1 - row) * width + x) * 4 + c]);
        return out;
    };
    const auto read = [&]<class Raw>(GLenum format, GLenum type, Raw /*tag*/) {
        std::vector<Raw> raw(pixels * 4);
        const ReadFramebufferScope scope(framebuffer_);
        GLint pack_buffer = 0;
        GLint pack_alignment = 0;
        glGetIntegerv(GL_PIXEL_PACK_BUFFER_BINDING, &pack_buffer);
        glGetIntegerv(GL_PACK_ALIGNMENT, &pack_alignment);
        glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glReadBuffer(GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(index));
        glReadPixels(0, 0, width_, height_, format, type, raw.data());
        glPixelStorei(GL_PACK_ALIGNMENT, pack_alignment);
        glBindBuffer(GL_PIXEL_PACK_BUFFER, static_cast<GLuint>(pack_buffer));
        gl_check("read framebuffer color attachment");
        return raw;
    };
    if constexpr (std::is_same_v<T, std::uint8_t>) {
        if (info.kind == Kind::unorm && info.bits == 8)
            return narrow(read(GL_RGBA, GL_UNSIGNED_BYTE, std::uint8_t{}));
        if (info.kind == Kind::unsigned_int && info.bits == 8)
            return narrow(read(GL_RGBA_INTEGER, GL_UNSIGNED_INT, std::uint32_t{}));
    } else if constexpr (std::is_same_v<T, std::uint32_t>) {
        if (info.kind == Kind::unsigned_int)
            return narrow(read(GL_RGBA_INTEGER, GL_UNSIGNED_INT, std::uint32_t{}));
    } else if constexpr (std::is_same_v<T, std::int32_t>) {
        if (info.kind == Kind::signed_int)
            return narrow(read(GL_RGBA_INTEGER, GL_INT, std::int32_t{}));
    } else if constexpr (std::is_same_v<T, float>) {
        if (info.kind == Kind::unorm || info.kind == Kind::floating)
            return narrow(read(GL_RGBA, GL_FLOAT, float{}));
    }
    throw std::invalid_argument(fmt::format(
        "framebuffer attachment {} (format 0x{:04x}) cannot be read as this element type", index,
        info.internal_format));
}

template std::vector<std::uint8_t> Framebuffer::read_color<std::uint8_t>(std::size_t) const;
template std::vector<std::uint32_t> Framebuffer::read_color<std::uint32_t>(std::size_t) const;
template std::vector<std::int32_t> Framebuffer::read_color<std::int32_t>(std::size_t) const;
template std::vector<float> Framebuffer::read_color<float>(std::size_t) const;

std::vector<float> Framebuffer::read_depth() const {
    if (depth_ == 0) throw std::logic_error("framebuffer has no depth attachment");
    const auto width = static_cast<std::size_t>(width_);
    const auto height = static_cast<std::size_t>(height_);
    std::vector<float> raw(width * height);
    {
        const ReadFramebufferScope scope(framebuffer_);
        GLint pack_buffer = 0;
        glGetIntegerv(GL_PIXEL_PACK_BUFFER_BINDING, &pack_buffer);
        glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
        glReadPixels(0, 0, width_, height_, GL_DEPTH_COMPONENT, GL_FLOAT, raw.data());
        glBindBuffer(GL_PIXEL_PACK_BUFFER, static_cast<GLuint>(pack_buffer));
        gl_check("read framebuffer depth");
    }
    return flip_rows(raw, width, height);
}

}  // namespace gridshadow
