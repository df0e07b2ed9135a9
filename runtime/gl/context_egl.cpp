// Headless EGL: for GPUs without a display (NVIDIA servers) and Mesa without X. Displays are
// tried in order of how directly they reach a GPU: each EGL device, Mesa's surfaceless
// platform, then the default display. Rendering goes into FBOs, so no surface is needed where
// EGL_KHR_surfaceless_context exists; otherwise a 1x1 pbuffer stands in.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "context_backends.hpp"

namespace gridshadow::detail {
namespace {

const char* egl_error_name(EGLint error) {
    switch (error) {
        case EGL_SUCCESS: return "EGL_SUCCESS";
        case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
        case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
        case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
        case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
        case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
        case EGL_BAD_CURRENT_SURFACE: return "EGL_BAD_CURRENT_SURFACE";
        case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
        case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
        case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
        case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
        case EGL_BAD_NATIVE_PIXMAP: return "EGL_BAD_NATIVE_PIXMAP";
        case EGL_BAD_NATIVE_WINDOW: return "EGL_BAD_NATIVE_WINDOW";
        case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
        default: return "unknown EGL error";
    }
}

std::string last_egl_error() { return egl_error_name(eglGetError()); }

/// Whether the space-separated extension list `list` (may be null) names `extension`.
bool has_extension(const char* list, const char* extension) {
    if (list == nullptr) return false;
    const std::size_t length = std::strlen(extension);
    for (const char* p = list; (p = std::strstr(p, extension)) != nullptr; p += length) {
        const bool starts = p == list || p[-1] == ' ';
        const bool ends = p[length] == ' ' || p[length] == '\0';
        if (starts && ends) return true;
    }
    return false;
}

// eglTerminate ends a display for every context on it, and EGL hands out the same display
// handle to everyone asking for the same device: count our users and terminate after the last.
std::map<EGLDisplay, int>& display_users() {
    static std::map<EGLDisplay, int> users;
    return users;
}

void release_display(EGLDisplay display) {
    auto& users = display_users();
    const auto it = users.find(display);
    if (it == users.end()) return;
    if (--it->second == 0) {
        users.erase(it);
        eglTerminate(display);
    }
}

/// A display to try, with a name for description() and error messages.
struct Candidate {
    EGLDisplay display;
    std::string name;
};

std::vector<Candidate> candidate_displays(std::vector<std::string>& failures) {
    std::vector<Candidate> candidates;
    // Null without EGL_EXT_client_extensions; then only the default display is left.
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (has_extension(client, "EGL_EXT_platform_device") && get_platform_display != nullptr) {
        auto query_devices =
            reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
        auto query_device_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
            eglGetProcAddress("eglQueryDeviceStringEXT"));
        EGLint count = 0;
        if (query_devices != nullptr && query_devices(0, nullptr, &count) == EGL_TRUE &&
            count > 0) {
            std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count));
            if (query_devices(count, devices.data(), &count) == EGL_TRUE) {
                devices.resize(static_cast<std::size_t>(count));
                for (std::size_t i = 0; i < devices.size(); ++i) {
                    std::string name = fmt::format("EGL device {}", i);
                    if (query_device_string != nullptr) {
                        const char* extensions = query_device_string(devices[i], EGL_EXTENSIONS);
                        const char* file =
                            has_extension(extensions, "EGL_EXT_device_drm")
                                ? query_device_string(devices[i], EGL_DRM_DEVICE_FILE_EXT)
                                : nullptr;
                        if (file != nullptr)
                            name += fmt::format(" [{}]", file);
                        else if (has_extension(extensions, "EGL_MESA_device_software"))
                            name += " [software]";
                    }
                    EGLDisplay display =
                        get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
                    if (display != EGL_NO_DISPLAY)
                        candidates.push_back({display, std::move(name)});
                    else
                        failures.push_back(fmt::format("{}: no display ({})", name,
                                                       last_egl_error()));
                }
            }
        } else {
            failures.push_back("no EGL devices");
        }
    }
    if (has_extension(client, "EGL_MESA_platform_surfaceless") && get_platform_display != nullptr) {
        EGLDisplay display =
            get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        if (display != EGL_NO_DISPLAY)
            candidates.push_back({display, "EGL Mesa surfaceless"});
        else
            failures.push_back(fmt::format("Mesa surfaceless: no display ({})", last_egl_error()));
    }
    EGLDisplay display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (display != EGL_NO_DISPLAY)
        candidates.push_back({display, "EGL default display"});
    else
        failures.push_back("default display: none");
    return candidates;
}

class EglContext final : public GlContext {
public:
    explicit EglContext(const ContextOptions&) : GlContext(Backend::egl) {
        std::vector<std::string> failures;
        const std::vector<Candidate> candidates = candidate_displays(failures);
        for (const Candidate& candidate : candidates) {
            std::string failure = open(candidate.display);
            if (failure.empty()) {
                try {
                    finish_setup("EGL", candidate.name);
                    return;
                } catch (const std::runtime_error& e) {
                    failure = e.what();
                }
            }
            failures.push_back(fmt::format("{}: {}", candidate.name, failure));
            close();
        }
        std::string reasons;
        for (const std::string& failure : failures)
            reasons += (reasons.empty() ? "" : "; ") + failure;
        // Without any display glvnd found no EGL driver at all.
        throw std::runtime_error(fmt::format(
            "EGL: {} ({})", candidates.empty() ? "no device found" : "no usable display", reasons));
    }

    ~EglContext() override { close(); }

    Proc proc_address(const char* name) const override { return eglGetProcAddress(name); }

protected:
    void bind_native() override {
        // The bound API is per thread, so a thread that used GLES since must rebind.
        if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE ||
            eglMakeCurrent(display_, surface_, surface_, context_) != EGL_TRUE)
            throw std::runtime_error(fmt::format("eglMakeCurrent failed ({})", last_egl_error()));
    }

private:
    /// Initializes `display` and creates the context and (if needed) pbuffer on it.
    /// Returns an empty string on success, else why not.
    std::string open(EGLDisplay display) {
        EGLint major = 0;
        EGLint minor = 0;
        if (eglInitialize(display, &major, &minor) != EGL_TRUE)
            return fmt::format("eglInitialize failed ({})", last_egl_error());
        display_ = display;
        ++display_users()[display];
        if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE)
            return fmt::format("no desktop OpenGL ({})", last_egl_error());
        const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
        const bool surfaceless = has_extension(extensions, "EGL_KHR_surfaceless_context");
        const bool create_context = (major > 1 || minor >= 5) ||
                                    has_extension(extensions, "EGL_KHR_create_context");
        if (!create_context) return "cannot request a core profile (no EGL_KHR_create_context)";

        // A pbuffer-capable config keeps the fallback open; surfaceless needs none.
        EGLConfig config = nullptr;
        bool pbuffer_config = false;
        for (const EGLint surface_type : {EGL_PBUFFER_BIT, 0}) {
            const EGLint attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE,
                                         surface_type,        EGL_RED_SIZE,   8,
                                         EGL_GREEN_SIZE,      8,              EGL_BLUE_SIZE,
                                         8,                   EGL_NONE};
            EGLint count = 0;
            if (eglChooseConfig(display, attributes, &config, 1, &count) == EGL_TRUE &&
                count > 0) {
                pbuffer_config = surface_type != 0;
                break;
            }
            config = nullptr;
            if (!surfaceless) break;
        }
        if (config == nullptr) return "no OpenGL-renderable config";

        static constexpr EGLint versions[][2] = {{4, 5}, {4, 3}, {4, 1}, {3, 3}};
        for (const auto& version : versions) {
            const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                         version[0],
                                         EGL_CONTEXT_MINOR_VERSION,
                                         version[1],
                                         EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                         EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                         EGL_NONE};
            context_ = eglCreateContext(display, config, EGL_NO_CONTEXT, attributes);
            if (context_ != EGL_NO_CONTEXT) break;
        }
        if (context_ == EGL_NO_CONTEXT)
            return fmt::format("cannot create a core context 4.5 down to 3.3 ({})",
                               last_egl_error());

        if (surfaceless &&
            eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) == EGL_TRUE)
            return {};
        if (!pbuffer_config) return "surfaceless make-current failed and no pbuffer config";
        const EGLint pbuffer_attributes[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
        surface_ = eglCreatePbufferSurface(display, config, pbuffer_attributes);
        if (surface_ == EGL_NO_SURFACE)
            return fmt::format("cannot create a pbuffer ({})", last_egl_error());
        return {};
    }

    void close() noexcept {
        forget_current();
        if (display_ == EGL_NO_DISPLAY) return;
        if (context_ != EGL_NO_CONTEXT && eglGetCurrentContext() == context_)
            eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (surface_ != EGL_NO_SURFACE) eglDestroySurface(display_, surface_);
        if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
        surface_ = EGL_NO_SURFACE;
        context_ = EGL_NO_CONTEXT;
        release_display(display_);
        display_ = EGL_NO_DISPLAY;
    }

    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
    EGLSurface surface_ = EGL_NO_SURFACE;
};

}  // namespace

std::unique_ptr<GlContext> create_egl_context(const ContextOptions& options) {
    return std::make_unique<EglContext>(options);
}

}  // namespace gridshadow::detail
