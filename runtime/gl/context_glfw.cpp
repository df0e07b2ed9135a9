// GLFW: a window for the interactive viewer. Needs a display: glfwInit fails without DISPLAY
// (docs/design.md §8), so that case gets a message pointing at the offscreen backends.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "context_backends.hpp"

namespace gridshadow::detail {
namespace {

// GLFW reports errors through a callback; keep the last one for our one-line messages.
std::string& last_glfw_error() {
    static std::string error;
    return error;
}

void on_glfw_error(int code, const char* description) {
    last_glfw_error() = fmt::format("{} (0x{:x})", description != nullptr ? description : "?",
                                    code);
}

// glfwInit/glfwTerminate are process-wide: terminate after the last window is gone.
int g_glfw_users = 0;

void acquire_glfw() {
    if (g_glfw_users == 0) {
        const char* display = std::getenv("DISPLAY");
        const char* wayland = std::getenv("WAYLAND_DISPLAY");
        if ((display == nullptr || *display == '\0') && (wayland == nullptr || *wayland == '\0'))
            throw std::runtime_error(
                "GLFW: no display (DISPLAY is not set); offscreen rendering needs the osmesa or "
                "egl backend");
        glfwSetErrorCallback(on_glfw_error);
        last_glfw_error().clear();
        if (glfwInit() != GLFW_TRUE)
            throw std::runtime_error(fmt::format("GLFW: cannot initialize (DISPLAY={}): {}",
                                                 display != nullptr ? display : "",
                                                 last_glfw_error()));
    }
    ++g_glfw_users;
}

void release_glfw() noexcept {
    if (g_glfw_users > 0 && --g_glfw_users == 0) glfwTerminate();
}

class GlfwContext final : public GlContext {
public:
    explicit GlfwContext(const ContextOptions& options) : GlContext(Backend::glfw) {
        acquire_glfw();
        static constexpr int versions[][2] = {{4, 5}, {4, 3}, {4, 1}, {3, 3}};
        for (const auto& version : versions) {
            glfwDefaultWindowHints();
            glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_API);
            glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, version[0]);
            glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, version[1]);
            glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
            glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
            glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
            glfwWindowHint(GLFW_DEPTH_BITS, 24);
            glfwWindowHint(GLFW_STENCIL_BITS, 8);
            window_ = glfwCreateWindow(options.width, options.height, options.title.c_str(),
                                       nullptr, nullptr);
            if (window_ != nullptr) break;
        }
        if (window_ == nullptr) {
            const std::string error = last_glfw_error();
            release_glfw();
            throw std::runtime_error(fmt::format(
                "GLFW: cannot create a window with a 4.5 to 3.3 core context: {}", error));
        }
        try {
            finish_setup("GLFW", "GLFW");
        } catch (...) {
            destroy();
            throw;
        }
    }

    ~GlfwContext() override { destroy(); }

    GLFWwindow* window() const override { return window_; }
    void swap_buffers() override { glfwSwapBuffers(window_); }
    Proc proc_address(const char* name) const override { return glfwGetProcAddress(name); }

protected:
    void bind_native() override {
        last_glfw_error().clear();
        glfwMakeContextCurrent(window_);
        if (glfwGetCurrentContext() != window_)
            throw std::runtime_error(
                fmt::format("glfwMakeContextCurrent failed: {}", last_glfw_error()));
    }

private:
    void destroy() noexcept {
        forget_current();
        if (window_ == nullptr) return;
        if (glfwGetCurrentContext() == window_) glfwMakeContextCurrent(nullptr);
        glfwDestroyWindow(window_);
        window_ = nullptr;
        release_glfw();
    }

    GLFWwindow* window_ = nullptr;
};

}  // namespace

std::unique_ptr<GlContext> create_glfw_context(const ContextOptions& options) {
    return std::make_unique<GlfwContext>(options);
}

}  // namespace gridshadow::detail
