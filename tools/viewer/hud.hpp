#pragma once
// The imgui panel: what is being traced and how fast, the grid's statistics, the light, and the
// controls that change method, parameters and overlays while the viewer runs.

#include <cstddef>
#include <cstdint>
#include <string>

#include <glm/vec2.hpp>

#include "grid_overlay.hpp"
#include "grid_stats.hpp"
#include "orbit_camera.hpp"
#include "scene_job.hpp"
#include "view_settings.hpp"

struct GLFWwindow;

namespace gridshadow::viewer {

/// Read-only facts the HUD shows.
struct HudInfo {
    std::string input;           ///< file name of the scene
    std::size_t triangles = 0;   ///< all triangles (casters and receivers)
    std::size_t casters = 0;
    std::string gl_description;  ///< renderer and GL version
    std::string lp_threads;      ///< LP_NUM_THREADS, empty when unset
    double fps = 0.0;            ///< 1000 / frame_ms
    double frame_ms = 0.0;       ///< wall time of the last frame that traced shadows, to the swap
    double gpu_ms = 0.0;         ///< the same frame's shadow rendering, GPU timer query
    unsigned long frames_drawn = 0;    ///< window redraws so far
    unsigned long shadow_renders = 0;  ///< ShadowRenderer::render calls so far
    /// Pixels of the last shadow frame a loop cap cut and no resume pass finished (code 3).
    unsigned unfinished_pixels = 0;
    int resume_passes = 0;             ///< resume passes the last shadow frame drew
    bool on_demand = true;             ///< false with --continuous
    bool busy = false;                 ///< a load or build is running
    double progress = 0.0;
    std::string job;
    double job_seconds = 0.0;
    bool have_grid = false;
    GridKey key;
    const GridStats* stats = nullptr;
    double build_seconds = 0.0;
    int texture_pages = 0;
    std::int64_t texture_bytes = 0;
    const GridLines* lines = nullptr;
    Light light;
    const LightRig* light_rig = nullptr;
    int accumulated_samples = 0;  ///< an area light: samples per pixel in the image so far
    Camera camera;
    std::string shader_source;  ///< "embedded" or the folder shaders were last loaded from
    std::string shader_dir;     ///< where R reloads from
    std::string shader_error;   ///< last reload's compile error, empty when it worked
    std::string message;        ///< last event worth a line (screenshot saved, load failed)
    bool message_is_error = false;
};

/// What the person asked for with the HUD's buttons this frame. Edits of settings happen in
/// place; these are the one-shot requests.
struct HudActions {
    bool reload_shaders = false;
    bool frame_scene = false;
    bool reset_light = false;
    bool screenshot = false;
    bool grid_lines_changed = false;  ///< the line limit changed: rebuild the wireframe
    bool directional_changed = false;
    bool directional = false;
};

class Hud {
public:
    /// Sets up imgui with its GLFW and OpenGL 3 backends for `window` (callbacks are forwarded by
    /// the app, so it decides what imgui gets). Throws std::runtime_error if imgui's GL loader
    /// cannot start.
    explicit Hud(GLFWwindow* window);
    ~Hud();
    Hud(const Hud&) = delete;
    Hud& operator=(const Hud&) = delete;

    /// Builds and renders this frame's panel into the bound default framebuffer. `settings` is
    /// edited in place; the budget and resolution fields change only when an edit is applied
    /// (slider released or Rebuild pressed), so dragging never starts a build per step.
    HudActions draw(ViewSettings& settings, const HudInfo& info, glm::ivec2 viewport);

    /// Whether imgui uses the mouse or keyboard now (a drag over the panel, typing in a field);
    /// then the viewer's own gestures and keys stay off.
    [[nodiscard]] static bool wants_mouse();
    [[nodiscard]] static bool wants_keyboard();

private:
    // Edited values not yet applied.
    int budget_edit_ = 0, uniform_edit_ = 0;
    float bias_edit_ = 0.0f;
    // The applied values last seen, so edits follow changes made elsewhere (keys, a .gsg load).
    uint32_t budget_seen_ = 0;
    int uniform_seen_ = 0;
    float bias_seen_ = -1.0f;
};

}  // namespace gridshadow::viewer
