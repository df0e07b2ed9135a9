#include "gl_context.hpp"

#include <glad/gl.h>

#include "gl_loader.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "context_backends.hpp"

namespace gridshadow {
namespace {

// glad keeps one global function table. These say which context it was loaded for and which
// context GlContext last made current, so switching contexts reloads it only when needed.
GlContext* g_loaded_for = nullptr;
GlContext* g_current = nullptr;

GLADapiproc load_proc(void* context, const char* name) {
    return static_cast<const GlContext*>(context)->proc_address(name);
}

std::string gl_string(GLenum name) {
    const auto* text = reinterpret_cast<const char*>(glGetString(name));
    return text != nullptr ? std::string(text) : std::string("?");
}

}  // namespace

std::string_view backend_name(Backend backend) {
    switch (backend) {
        case Backend::osmesa: return "osmesa";
        case Backend::egl: return "egl";
        case Backend::glfw: return "glfw";
    }
    return "?";
}

Backend parse_backend(const std::string& name) {
    for (const Backend backend : {Backend::osmesa, Backend::egl, Backend::glfw})
        if (name == backend_name(backend)) return backend;
    throw std::invalid_argument(
        fmt::format("unknown GL backend '{}': choose osmesa, egl or glfw", name));
}

GlContext::~GlContext() { forget_current(); }

void GlContext::make_current() {
    bind_native();
    g_current = this;
    if (g_loaded_for != this) {
        // The table is stale from here on until the load succeeds.
        g_loaded_for = nullptr;
        if (gridshadow_gladLoadGLUserPtr(load_proc, this) == 0)
            throw std::runtime_error("glad: cannot load OpenGL entry points for this context");
        g_loaded_for = this;
    }
}

void GlContext::forget_current() noexcept {
    if (g_current == this) g_current = nullptr;
    if (g_loaded_for == this) g_loaded_for = nullptr;
}

void GlContext::finish_setup(std::string_view prefix, std::string_view detail) {
    try {
        make_current();
    } catch (const std::runtime_error& e) {
        throw std::runtime_error(fmt::format("{}: {}", prefix, e.what()));
    }
    GLint major = 0;
    GLint minor = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    gl_version_ = major * 10 + minor;
    GLint profile = 0;
    if (gl_version_ >= 32) glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
    const std::string version = gl_string(GL_VERSION);
    if (gl_version_ < 33 || (profile & GL_CONTEXT_CORE_PROFILE_BIT) == 0)
        throw std::runtime_error(
            fmt::format("{}: got OpenGL '{}', need 3.3 core or newer", prefix, version));
    description_ = fmt::format("{}, OpenGL {} ({})", gl_string(GL_RENDERER), version, detail);
    vendor_ = gl_string(GL_VENDOR);
}

void load_gl_entry_points(const GetProcAddress& get_proc_address, int min_version) {
    if (!get_proc_address) throw std::runtime_error("GL: no getProcAddress function given");
    g_loaded_for = nullptr;  // whatever the table held, it is the caller's now
    const auto load = [](void* user, const char* name) -> GLADapiproc {
        return reinterpret_cast<GLADapiproc>((*static_cast<const GetProcAddress*>(user))(name));
    };
    if (gridshadow_gladLoadGLUserPtr(load, const_cast<GetProcAddress*>(&get_proc_address)) == 0)
        throw std::runtime_error("GL: the getProcAddress function gives no OpenGL entry points (is a context current?)");
    GLint major = 0, minor = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    if (major * 10 + minor < min_version)
        throw std::runtime_error(fmt::format("GL: the current context is OpenGL {}.{}; gridshadow needs {}.{} or newer",
                                             major, minor, min_version / 10, min_version % 10));
}

std::unique_ptr<GlContext> create_context(const ContextOptions& options) {
    if (options.width <= 0 || options.height <= 0)
        throw std::invalid_argument(fmt::format("GL context size {}x{} must be positive",
                                                options.width, options.height));
    switch (options.backend) {
        case Backend::osmesa: return detail::create_osmesa_context(options);
        case Backend::egl: return detail::create_egl_context(options);
        case Backend::glfw: return detail::create_glfw_context(options);
    }
    throw std::invalid_argument("unknown GL backend");
}

bool backend_available(Backend backend, std::string* why) {
    GlContext* const previous = g_current;
    bool available = true;
    try {
        ContextOptions options;
        options.backend = backend;
        options.width = 16;
        options.height = 16;
        options.visible = false;
        const auto probe = create_context(options);
    } catch (const std::runtime_error& e) {
        available = false;
        if (why != nullptr) *why = e.what();
    }
    if (previous != nullptr) previous->make_current();
    return available;
}

}  // namespace gridshadow
