#pragma once
/// \file
/// GL contexts the library can make for a caller that has none: offscreen (OSMesa, EGL) for
/// automated tests and batch rendering, or a GLFW window. A renderer that has its own context
/// never needs this header (GpuGrid takes the caller's loader).

#include <memory>
#include <string>
#include <string_view>

// GLFW's own header declares `typedef struct GLFWwindow GLFWwindow;`, which this matches, so
// code that only needs a context does not pull GLFW (or its GL header) in.
struct GLFWwindow;

namespace gridshadow {

/// Where a GL context comes from. OSMesa is the default because it works everywhere the
/// project builds (tests, CPU-only machines); EGL is headless on GPUs without a display; GLFW
/// opens a window and needs a display (docs/design.md §6, §8).
enum class Backend { osmesa, egl, glfw };

/// "osmesa", "egl" or "glfw".
[[nodiscard]] std::string_view backend_name(Backend backend);

/// Parses "osmesa", "egl" or "glfw" (exact, lower case). Throws std::invalid_argument naming the
/// valid choices otherwise.
[[nodiscard]] Backend parse_backend(const std::string& name);

/// What to create. Every backend asks for a 4.5 core profile and accepts down to 3.3 core.
struct ContextOptions {
    Backend backend = Backend::osmesa;
    /// Size of the default framebuffer in pixels: the GLFW window's client area, the OSMesa
    /// buffer. EGL has none (it renders into FBOs only), so EGL ignores it.
    int width = 1024;
    int height = 1024;
    /// GLFW only: whether the window is shown (an invisible window still has a back buffer).
    bool visible = true;
    /// GLFW only: window title.
    std::string title = "gridshadow";
};

/// One OpenGL context, current on the creating thread when returned, with the glad function
/// table loaded for it. GL is single-threaded here: use one thread for all contexts.
/// Several contexts, even of different backends, may exist at once; make_current() switches
/// and re-points the global glad table, because OSMesa and EGL hand out different entry points.
class GlContext {
public:
    GlContext(const GlContext&) = delete;
    GlContext& operator=(const GlContext&) = delete;
    virtual ~GlContext();

    /// Makes this context current on the calling thread and loads glad for it if another
    /// context was loaded last. Throws std::runtime_error if the backend refuses.
    void make_current();

    /// Which backend made it.
    [[nodiscard]] Backend backend() const { return backend_; }

    /// One line: "GL_RENDERER, OpenGL GL_VERSION (backend detail)", e.g.
    /// "llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Core Profile) Mesa 22.3.6 (OSMesa)".
    [[nodiscard]] const std::string& description() const { return description_; }
    /// GL_VENDOR: "Mesa", "NVIDIA Corporation", ...
    [[nodiscard]] const std::string& vendor() const { return vendor_; }

    /// Context version as major * 10 + minor (45 for 4.5), from GL_MAJOR/MINOR_VERSION.
    [[nodiscard]] int gl_version() const { return gl_version_; }

    /// The GLFW window of a GLFW context; nullptr for the offscreen backends.
    [[nodiscard]] virtual GLFWwindow* window() const { return nullptr; }

    /// Presents the back buffer (GLFW); no-op offscreen. Read pixels for screenshots before
    /// calling it: the front buffer reads as zeros under Xvfb (docs/design.md §8).
    virtual void swap_buffers() {}

    /// A GL entry point, type-erased as loaders (glad, imgui) want it.
    using Proc = void (*)();

    /// Address of GL function `name` from this backend (OSMesaGetProcAddress,
    /// eglGetProcAddress, glfwGetProcAddress), or nullptr. Valid while this context is current.
    [[nodiscard]] virtual Proc proc_address(const char* name) const = 0;

protected:
    explicit GlContext(Backend backend) : backend_(backend) {}

    /// Backend-specific: make the native context current; throw std::runtime_error on failure.
    virtual void bind_native() = 0;

    /// Called once at the end of the most-derived constructor (so the virtuals resolve):
    /// makes the context current, loads glad, checks for >= 3.3 core and fills description().
    /// `detail` goes in the parentheses of description(). Throws std::runtime_error as
    /// "<prefix>: <reason>".
    void finish_setup(std::string_view prefix, std::string_view detail);

    /// Called by derived destructors before they destroy the native context, so the global
    /// glad table is never left pointing at a destroyed context.
    void forget_current() noexcept;

private:
    Backend backend_;
    std::string description_;
    std::string vendor_;
    int gl_version_ = 0;
};

/// Creates a context for `options.backend`; it is current when returned. Throws
/// std::runtime_error with one line saying why on failure, e.g.
/// "GLFW: no display (DISPLAY is not set); offscreen rendering needs the osmesa or egl backend".
[[nodiscard]] std::unique_ptr<GlContext> create_context(const ContextOptions& options);

/// Whether `backend` can create a context here, by trying it (it creates a context). On false,
/// `why` (if given) receives the one-line reason create_context would throw. The context that
/// was current before (if made current through GlContext) is current again afterwards.
[[nodiscard]] bool backend_available(Backend backend, std::string* why = nullptr);

}  // namespace gridshadow
