#pragma once
// The viewer: one GLFW window, the shadow renderer drawing into its own textures, the display,
// wireframe and HUD on top, and a main loop that sleeps in glfwWaitEvents until something
// changes (render on demand: an idle viewer costs no CPU even with a software GL).

#include "accumulator.hpp"
#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include <gridshadow/gl_context.hpp>
#include <gridshadow/shadow_renderer.hpp>

#include "grid_overlay.hpp"
#include "hud.hpp"
#include "image_display.hpp"
#include "orbit_camera.hpp"
#include "scene_job.hpp"
#include "viewer_options.hpp"

namespace gridshadow::viewer {

/// Opens the window and runs until it is closed (or the scripted frames are done). Returns the
/// exit status; errors are printed as one line on stderr. Without a display it says so, points
/// at gridshadow-render and returns 1.
[[nodiscard]] int run_viewer(const ViewerOptions& options);

class ViewerApp {
public:
    /// Opens the window (throws std::runtime_error when GLFW cannot) and starts loading the input.
    explicit ViewerApp(const ViewerOptions& options);
    ~ViewerApp();
    ViewerApp(const ViewerApp&) = delete;
    ViewerApp& operator=(const ViewerApp&) = delete;

    /// The main loop; returns the exit status.
    int run();

    // GLFW callbacks (viewer_input.cpp); public so the C trampolines can reach them.
    void on_key(int key, int scancode, int action, int mods);
    void on_char(unsigned codepoint);
    void on_mouse_button(int button, int action, int mods);
    void on_cursor(double x, double y);
    void on_scroll(double dx, double dy);
    void on_drop(int count, const char** paths);
    void on_framebuffer_size(int width, int height);
    void on_refresh();

private:
    // What the renderer was (or is to be) built with; any difference means a new one.
    struct RendererConfig {
        Method method = Method::twolevel;
        int width = 0, height = 0;
        int shadowmap_size = 0;
        float shadowmap_bias = 0.0f;
        bool cost_counters = false;
        Shading shading = Shading::smooth;
        std::optional<std::filesystem::path> shader_dir;
        bool area = false;  ///< an area light (the renderer samples it)
        int samples = 1;
        bool operator==(const RendererConfig&) const = default;
    };
    struct CachedGrid {
        ShadowGrid grid;
        GridStats stats;
        double build_seconds = 0.0;
    };
    enum class Drag { none, orbit, pan, light };

    void install_callbacks();
    void wait_for_events();
    void poll_job();
    void sync_grid();
    void sync_renderer();
    void draw_frame(bool scripted_screenshot);
    void apply(const HudActions& actions);
    void scripted_step();
    [[nodiscard]] bool settled() const;
    [[nodiscard]] RendererConfig wanted_config() const;
    [[nodiscard]] HudInfo hud_info() const;
    void start_load(const std::filesystem::path& path);
    void set_grid(const ShadowGrid& grid, const GridKey& key, const GridStats& stats);
    void frame_scene();
    void reset_light();
    void request_redraw(int frames = 2) { redraw_frames_ = std::max(redraw_frames_, frames); }
    void view_changed() {
        view_dirty_ = true;
        request_redraw();
    }
    void save_numbered_screenshot();
    void report(std::string message, bool error);
    [[nodiscard]] float image_aspect() const;
    [[nodiscard]] float scene_radius() const;
    void print_scripted_summary() const;

    ViewerOptions options_;
    ViewSettings settings_;
    // Declared first so it is destroyed last: everything below may own GL objects.
    std::unique_ptr<GlContext> context_;
    GLFWwindow* window_ = nullptr;
    std::unique_ptr<Hud> hud_;
    std::unique_ptr<ImageDisplay> display_;
    std::unique_ptr<GridOverlay> overlay_;
    SceneJob job_;

    std::optional<PreparedScene> scene_;
    std::filesystem::path scene_path_;
    Bounds scene_bounds_;  // all triangles
    std::size_t casters_ = 0;
    bool first_scene_ = true;
    GridKey grid_key_;
    GridStats grid_stats_;
    double build_seconds_ = 0.0;
    unsigned long grid_generation_ = 0;
    std::map<GridKey, CachedGrid> grid_cache_;
    GridLines grid_lines_;
    bool lines_dirty_ = true;
    std::optional<std::filesystem::path> pending_load_;

    std::unique_ptr<ShadowRenderer> renderer_;
    RendererConfig renderer_config_;
    unsigned long renderer_grid_generation_ = 0;
    // A configuration that failed to build, so the loop does not retry it every frame.
    std::optional<RendererConfig> failed_config_;
    unsigned long failed_grid_generation_ = 0;
    std::optional<std::filesystem::path> active_shader_dir_;  // nullopt: the embedded shaders
    bool reload_requested_ = false;
    std::string shader_error_;

    OrbitCamera camera_;
    LightRig light_;
    bool view_dirty_ = true;
    /// The light as the settings shape it, the one the renderer draws.
    [[nodiscard]] Light current_light() const;
    /// An area light's image, accumulating while nothing changes (accumulator.hpp).
    std::unique_ptr<Accumulator> accumulator_;
    int accumulated_samples_ = 0;
    Light last_light_;
    [[nodiscard]] bool accumulating() const {
        return renderer_ && renderer_config_.area && accumulated_samples_ < kMaxAccumulatedSamples;
    }

    Drag drag_ = Drag::none;
    double cursor_x_ = 0.0, cursor_y_ = 0.0;
    bool quit_ = false;
    int redraw_frames_ = 2;
    glm::ivec2 framebuffer_size_{0};
    double resize_time_ = -1.0;

    double gpu_ms_ = 0.0, frame_ms_ = 0.0;
    unsigned long frames_drawn_ = 0, shadow_renders_ = 0;
    std::string message_;
    bool message_is_error_ = false;
    bool screenshot_requested_ = false;

    int scripted_frame_ = 0;
    double scripted_t0_ = 0.0, scripted_t1_ = 0.0;
    std::vector<double> scripted_gpu_ms_;
    int exit_status_ = 0;
};

}  // namespace gridshadow::viewer
