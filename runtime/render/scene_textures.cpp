#include "scene_textures.hpp"

#include <stdexcept>
#include <string_view>

#include "gl_check.hpp"
#include "loop_cap.hpp"
#include "shader_program.hpp"

namespace gridshadow {
namespace {

struct GlFormat {
    GLenum internal, format, type;
};

GlFormat gl_format(TexelFormat f) {
    switch (f) {
        case TexelFormat::r32ui: return {GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT};
        case TexelFormat::rg32ui: return {GL_RG32UI, GL_RG_INTEGER, GL_UNSIGNED_INT};
        case TexelFormat::rgba32ui: return {GL_RGBA32UI, GL_RGBA_INTEGER, GL_UNSIGNED_INT};
        case TexelFormat::rgba32f: return {GL_RGBA32F, GL_RGBA, GL_FLOAT};
    }
    throw std::logic_error("texel format");
}

// The sampler of array NAME: gs_name (fetch.glsl).
std::string sampler_name(const std::string& name) {
    std::string s = "gs_";
    for (char c : name) s += static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    return s;
}

}  // namespace

TextureLimits query_texture_limits() {
    GLint buffer = 0, size = 0, layers = 0;
    glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &buffer);
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &size);
    glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &layers);
    const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const std::string_view name = renderer ? renderer : "";
    const bool gallivm = name.find("llvmpipe") != std::string_view::npos || name.find("softpipe") != std::string_view::npos;
    gl_check("querying texture limits");
    return {buffer, size, layers, gallivm ? kGallivmLoopCap : 0, gallivm};
}

namespace {

// The bindings the upload changes, put back as they were: the library may run in a caller's
// context (GpuGrid), whose state is the caller's.
class UploadState {
public:
    UploadState() {
        glGetIntegerv(GL_TEXTURE_BINDING_BUFFER, &texture_buffer_);
        glGetIntegerv(GL_TEXTURE_BINDING_2D_ARRAY, &texture_array_);
        glGetIntegerv(GL_TEXTURE_BUFFER_BINDING, &buffer_);
        glGetIntegerv(GL_PIXEL_UNPACK_BUFFER_BINDING, &unpack_buffer_);
        glGetIntegerv(GL_UNPACK_ALIGNMENT, &alignment_);
        glGetIntegerv(GL_UNPACK_ROW_LENGTH, &row_length_);
        glGetIntegerv(GL_UNPACK_IMAGE_HEIGHT, &image_height_);
        glGetIntegerv(GL_UNPACK_SKIP_PIXELS, &skip_pixels_);
        glGetIntegerv(GL_UNPACK_SKIP_ROWS, &skip_rows_);
        glGetIntegerv(GL_UNPACK_SKIP_IMAGES, &skip_images_);
        // The upload reads from client memory, tightly packed.
        glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        for (GLenum e : {GL_UNPACK_ROW_LENGTH, GL_UNPACK_IMAGE_HEIGHT, GL_UNPACK_SKIP_PIXELS, GL_UNPACK_SKIP_ROWS,
                         GL_UNPACK_SKIP_IMAGES})
            glPixelStorei(e, 0);
    }
    ~UploadState() {
        glBindTexture(GL_TEXTURE_BUFFER, static_cast<GLuint>(texture_buffer_));
        glBindTexture(GL_TEXTURE_2D_ARRAY, static_cast<GLuint>(texture_array_));
        glBindBuffer(GL_TEXTURE_BUFFER, static_cast<GLuint>(buffer_));
        glBindBuffer(GL_PIXEL_UNPACK_BUFFER, static_cast<GLuint>(unpack_buffer_));
        glPixelStorei(GL_UNPACK_ALIGNMENT, alignment_);
        glPixelStorei(GL_UNPACK_ROW_LENGTH, row_length_);
        glPixelStorei(GL_UNPACK_IMAGE_HEIGHT, image_height_);
        glPixelStorei(GL_UNPACK_SKIP_PIXELS, skip_pixels_);
        glPixelStorei(GL_UNPACK_SKIP_ROWS, skip_rows_);
        glPixelStorei(GL_UNPACK_SKIP_IMAGES, skip_images_);
    }
    UploadState(const UploadState&) = delete;
    UploadState& operator=(const UploadState&) = delete;

private:
    GLint texture_buffer_ = 0, texture_array_ = 0, buffer_ = 0, unpack_buffer_ = 0;
    GLint alignment_ = 4, row_length_ = 0, image_height_ = 0, skip_pixels_ = 0, skip_rows_ = 0, skip_images_ = 0;
};

}  // namespace

SceneTextures::SceneTextures(const PackedScene& packed) {
    const UploadState keep;
    for (const PackedArray* array : packed.arrays()) {
        const PackedArray& a = *array;
        const GlFormat f = gl_format(a.format);
        Texture& t = textures_.emplace_back();
        t.sampler = sampler_name(a.name);
        glGenTextures(1, &t.texture);
        if (a.layout.storage == TextureStorage::buffer) {
            t.target = GL_TEXTURE_BUFFER;
            glGenBuffers(1, &t.buffer);
            glBindBuffer(GL_TEXTURE_BUFFER, t.buffer);
            glBufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(a.words.size() * 4), a.words.data(),
                         GL_STATIC_DRAW);
            glBindTexture(GL_TEXTURE_BUFFER, t.texture);
            glTexBuffer(GL_TEXTURE_BUFFER, f.internal, t.buffer);
        } else {
            t.target = GL_TEXTURE_2D_ARRAY;
            glBindTexture(GL_TEXTURE_2D_ARRAY, t.texture);
            // Nearest and no mipmaps: texels are records, never filtered (docs/design.md §5).
            glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
            glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
            glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAX_LEVEL, 0);
            glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, static_cast<GLint>(f.internal), a.layout.width(),
                         a.layout.height(), a.layout.layers, 0, f.format, f.type, a.words.data());
        }
        gl_check(t.sampler.c_str());
        bytes_ += a.words.size() * 4;
    }
}

SceneTextures::~SceneTextures() {
    for (Texture& t : textures_) {
        glDeleteTextures(1, &t.texture);
        if (t.buffer) glDeleteBuffers(1, &t.buffer);
    }
}

void SceneTextures::bind(const ShaderProgram& program, int first_unit) const {
    bind_units(first_unit);
    for (std::size_t i = 0; i < textures_.size(); ++i) program.set(textures_[i].sampler, first_unit + static_cast<int>(i));
}

void SceneTextures::bind_units(int first_unit) const {
    GLint active = GL_TEXTURE0;
    glGetIntegerv(GL_ACTIVE_TEXTURE, &active);
    for (std::size_t i = 0; i < textures_.size(); ++i) {
        glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + first_unit + static_cast<int>(i)));
        glBindTexture(textures_[i].target, textures_[i].texture);
    }
    glActiveTexture(static_cast<GLenum>(active));
}

void SceneTextures::point_samplers(GLuint program, int first_unit) const {
    for (std::size_t i = 0; i < textures_.size(); ++i)
        glProgramUniform1i(program, glGetUniformLocation(program, textures_[i].sampler.c_str()), first_unit + static_cast<int>(i));
}

}  // namespace gridshadow
