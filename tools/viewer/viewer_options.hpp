#pragma once
// The viewer's command line: what to open, the first settings, and the scripted mode that lets
// tests and screenshots run it under Xvfb until it exits by itself.

#include <filesystem>
#include <optional>
#include <variant>

#include <gridshadow/build.hpp>
#include <gridshadow/view.hpp>

#include "view_settings.hpp"

namespace gridshadow::viewer {

struct ViewerOptions {
    /// .gsg, mesh or scene; default: the teapot of the source tree the viewer was built from.
    std::filesystem::path input;
    int width = 1280, height = 720;
    ViewSettings settings;
    /// twolevel budget; unset: a .gsg keeps its own grid, a mesh gets the builder's default.
    std::optional<uint32_t> budget;
    /// How a mesh or scene file becomes a scene (--up, --no-ground).
    FileSettings file;
    /// Replaces the default light (default_light of the casters).
    std::optional<Light> light;

    /// > 0: scripted mode, draw this many frames and exit.
    int frames = 0;
    /// Scripted mode: write the last frame (with the HUD) here.
    std::filesystem::path screenshot;
    /// Per scripted frame: camera azimuth step and light azimuth step, degrees.
    float orbit_degrees = 0.0f;
    float light_degrees = 0.0f;
    /// Scripted mode: print the run's statistics as one JSON object instead of one line.
    bool json = false;
    /// Reload the shaders from `shader_dir` once after the first frame (what R does).
    bool reload = false;
    std::filesystem::path shader_dir;
    /// Redraw every frame even when nothing changed (to compare with render on demand).
    bool continuous = false;
};

/// Parses argc/argv. Returns the options, or the exit status when the program should stop now
/// (--help: 0 after printing it; a bad argument: 1 after one line on stderr).
[[nodiscard]] std::variant<ViewerOptions, int> parse_viewer_options(int argc, char** argv);

}  // namespace gridshadow::viewer
