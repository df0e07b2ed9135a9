#include "gl_check.hpp"

#include <cstdio>
#include <stdexcept>

#include <fmt/format.h>

namespace gridshadow {
namespace {

const char* debug_source_name(GLenum source) {
    switch (source) {
        case GL_DEBUG_SOURCE_API: return "api";
        case GL_DEBUG_SOURCE_WINDOW_SYSTEM: return "window system";
        case GL_DEBUG_SOURCE_SHADER_COMPILER: return "shader compiler";
        case GL_DEBUG_SOURCE_THIRD_PARTY: return "third party";
        case GL_DEBUG_SOURCE_APPLICATION: return "application";
        default: return "other";
    }
}

const char* debug_type_name(GLenum type) {
    switch (type) {
        case GL_DEBUG_TYPE_ERROR: return "error";
        case GL_DEBUG_TYPE_DEPRECATED_BEHAVIOR: return "deprecated";
        case GL_DEBUG_TYPE_UNDEFINED_BEHAVIOR: return "undefined behavior";
        case GL_DEBUG_TYPE_PORTABILITY: return "portability";
        case GL_DEBUG_TYPE_PERFORMANCE: return "performance";
        default: return "other";
    }
}

void GLAD_API_PTR on_debug_message(GLenum source, GLenum type, GLuint /*id*/, GLenum severity,
                                   GLsizei length, const GLchar* message,
                                   const void* /*user*/) {
    const char* level = severity == GL_DEBUG_SEVERITY_HIGH ? "high" : "medium";
    std::fprintf(stderr, "GL debug [%s, %s, %s]: %.*s\n", debug_source_name(source),
                 debug_type_name(type), level, static_cast<int>(length), message);
}

}  // namespace

std::string gl_error_name(GLenum error) {
    switch (error) {
        case GL_NO_ERROR: return "GL_NO_ERROR";
        case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
        case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
        case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
        case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
        case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
        case GL_STACK_UNDERFLOW: return "GL_STACK_UNDERFLOW";
        case GL_STACK_OVERFLOW: return "GL_STACK_OVERFLOW";
        default: return fmt::format("GL error 0x{:04x}", error);
    }
}

void gl_check(const char* what) {
    std::string errors;
    // Bounded: a lost context may report GL_CONTEXT_LOST forever.
    for (int i = 0; i < 16; ++i) {
        const GLenum error = glGetError();
        if (error == GL_NO_ERROR) break;
        errors += (errors.empty() ? "" : ", ") + gl_error_name(error);
    }
    if (!errors.empty()) throw std::runtime_error(fmt::format("{}: {}", what, errors));
}

bool install_gl_debug_output() {
    if (!(GRIDSHADOW_GLAD_GL_VERSION_4_3 || GRIDSHADOW_GLAD_GL_KHR_debug) || glDebugMessageCallback == nullptr)
        return false;
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    glDebugMessageCallback(on_debug_message, nullptr);
    glDebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DONT_CARE, 0, nullptr, GL_FALSE);
    glDebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DEBUG_SEVERITY_HIGH, 0, nullptr, GL_TRUE);
    glDebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DEBUG_SEVERITY_MEDIUM, 0, nullptr,
                          GL_TRUE);
    return true;
}

}  // namespace gridshadow
