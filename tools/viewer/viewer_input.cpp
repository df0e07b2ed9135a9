// Mouse and keys: every event goes to imgui first, and becomes a camera or light gesture only
// when imgui does not want it (a drag that starts over the HUD moves a slider, not the camera).
#include <glad/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <backends/imgui_impl_glfw.h>
#include <fmt/format.h>

#include "viewer_app.hpp"

namespace gridshadow::viewer {
namespace {

// Degrees per pixel of drag, per arrow-key press; distance factor per page key.
constexpr float kOrbitPerPixel = 0.3f;
constexpr float kLightPerPixel = 0.3f;
constexpr float kLightKeyStep = 5.0f;
constexpr float kLightDistanceStep = 1.15f;

ViewerApp& app_of(GLFWwindow* w) { return *static_cast<ViewerApp*>(glfwGetWindowUserPointer(w)); }

}  // namespace

void ViewerApp::install_callbacks() {
    glfwSetWindowUserPointer(window_, this);
    glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int scancode, int action, int mods) {
        ImGui_ImplGlfw_KeyCallback(w, key, scancode, action, mods);
        app_of(w).on_key(key, scancode, action, mods);
    });
    glfwSetCharCallback(window_, [](GLFWwindow* w, unsigned c) {
        ImGui_ImplGlfw_CharCallback(w, c);
        app_of(w).on_char(c);
    });
    glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int button, int action, int mods) {
        ImGui_ImplGlfw_MouseButtonCallback(w, button, action, mods);
        app_of(w).on_mouse_button(button, action, mods);
    });
    glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double x, double y) { app_of(w).on_cursor(x, y); });
    glfwSetScrollCallback(window_, [](GLFWwindow* w, double dx, double dy) {
        ImGui_ImplGlfw_ScrollCallback(w, dx, dy);
        app_of(w).on_scroll(dx, dy);
    });
    glfwSetWindowFocusCallback(window_, [](GLFWwindow* w, int focused) {
        ImGui_ImplGlfw_WindowFocusCallback(w, focused);
        app_of(w).on_refresh();
    });
    glfwSetCursorEnterCallback(window_, [](GLFWwindow* w, int entered) {
        ImGui_ImplGlfw_CursorEnterCallback(w, entered);
        app_of(w).on_refresh();
    });
    glfwSetDropCallback(window_, [](GLFWwindow* w, int count, const char** paths) { app_of(w).on_drop(count, paths); });
    glfwSetFramebufferSizeCallback(window_, [](GLFWwindow* w, int width, int height) {
        app_of(w).on_framebuffer_size(width, height);
    });
    glfwSetWindowRefreshCallback(window_, [](GLFWwindow* w) { app_of(w).on_refresh(); });
}

void ViewerApp::on_key(int key, int /*scancode*/, int action, int mods) {
    request_redraw();
    if (action == GLFW_RELEASE || (settings_.hud && Hud::wants_keyboard())) return;
    const bool repeatable = key == GLFW_KEY_LEFT || key == GLFW_KEY_RIGHT || key == GLFW_KEY_UP ||
                            key == GLFW_KEY_DOWN || key == GLFW_KEY_PAGE_UP || key == GLFW_KEY_PAGE_DOWN;
    if (action == GLFW_REPEAT && !repeatable) return;
    if ((mods & (GLFW_MOD_CONTROL | GLFW_MOD_ALT | GLFW_MOD_SUPER)) != 0) return;
    switch (key) {
        case GLFW_KEY_LEFT: light_.orbit(-kLightKeyStep, 0.0f); view_changed(); break;
        case GLFW_KEY_RIGHT: light_.orbit(kLightKeyStep, 0.0f); view_changed(); break;
        case GLFW_KEY_UP: light_.orbit(0.0f, kLightKeyStep); view_changed(); break;
        case GLFW_KEY_DOWN: light_.orbit(0.0f, -kLightKeyStep); view_changed(); break;
        case GLFW_KEY_PAGE_UP: light_.scale_distance(1.0f / kLightDistanceStep); view_changed(); break;
        case GLFW_KEY_PAGE_DOWN: light_.scale_distance(kLightDistanceStep); view_changed(); break;
        case GLFW_KEY_F: frame_scene(); break;
        case GLFW_KEY_L: reset_light(); break;
        case GLFW_KEY_1: settings_.method = Method::twolevel; break;
        case GLFW_KEY_2: settings_.method = Method::uniform; break;
        case GLFW_KEY_3: settings_.method = Method::brute; break;
        case GLFW_KEY_4: settings_.method = Method::shadowmap; break;
        case GLFW_KEY_5: settings_.method = Method::bvh; break;
        case GLFW_KEY_G: settings_.grid_overlay = !settings_.grid_overlay; break;
        case GLFW_KEY_S:
            settings_.shading = settings_.shading == Shading::smooth ? Shading::flat : Shading::smooth;
            break;
        case GLFW_KEY_C:
            settings_.display = settings_.display == DisplayMode::cost ? DisplayMode::image : DisplayMode::cost;
            break;
        case GLFW_KEY_M:
            settings_.display = settings_.display == DisplayMode::mask ? DisplayMode::image : DisplayMode::mask;
            break;
        case GLFW_KEY_R: reload_requested_ = true; break;
        case GLFW_KEY_P: screenshot_requested_ = true; break;
        case GLFW_KEY_H: settings_.hud = !settings_.hud; break;
        case GLFW_KEY_ESCAPE:
        case GLFW_KEY_Q: quit_ = true; break;
        default: break;
    }
}

void ViewerApp::on_char(unsigned /*codepoint*/) { request_redraw(); }

void ViewerApp::on_mouse_button(int button, int action, int mods) {
    request_redraw();
    if (action == GLFW_RELEASE) {
        drag_ = Drag::none;
        return;
    }
    if (settings_.hud && Hud::wants_mouse()) return;
    glfwGetCursorPos(window_, &cursor_x_, &cursor_y_);
    if (button == GLFW_MOUSE_BUTTON_LEFT) drag_ = (mods & GLFW_MOD_SHIFT) != 0 ? Drag::pan : Drag::orbit;
    else if (button == GLFW_MOUSE_BUTTON_MIDDLE) drag_ = Drag::pan;
    else if (button == GLFW_MOUSE_BUTTON_RIGHT) drag_ = Drag::light;
}

void ViewerApp::on_cursor(double x, double y) {
    const auto dx = static_cast<float>(x - cursor_x_), dy = static_cast<float>(y - cursor_y_);
    cursor_x_ = x;
    cursor_y_ = y;
    // Hover highlights in the HUD need a redraw; the image itself only when a drag moves things.
    if (settings_.hud) request_redraw(1);
    switch (drag_) {
        case Drag::none: return;
        case Drag::orbit: camera_.orbit(-dx * kOrbitPerPixel, dy * kOrbitPerPixel); break;
        case Drag::pan: camera_.pan(dx, dy, framebuffer_size_.y); break;
        case Drag::light: light_.orbit(dx * kLightPerPixel, -dy * kLightPerPixel); break;
    }
    view_changed();
}

void ViewerApp::on_scroll(double /*dx*/, double dy) {
    request_redraw();
    if (settings_.hud && Hud::wants_mouse()) return;
    camera_.zoom(static_cast<float>(dy));
    view_changed();
}

void ViewerApp::on_drop(int count, const char** paths) {
    if (count < 1) return;
    // The newest drop wins; it starts as soon as the running job (if any) is done.
    pending_load_ = std::filesystem::path(paths[0]);
    report(fmt::format("loading dropped {}", pending_load_->string()), false);
}

void ViewerApp::on_framebuffer_size(int width, int height) {
    framebuffer_size_ = {width, height};
    resize_time_ = glfwGetTime();
    request_redraw();
}

void ViewerApp::on_refresh() { request_redraw(); }

}  // namespace gridshadow::viewer
