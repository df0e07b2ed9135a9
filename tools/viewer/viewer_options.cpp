#include "viewer_options.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli_parse.hpp"
#include "import_options.hpp"
#include "key_bindings.hpp"

namespace gridshadow::viewer {

std::variant<ViewerOptions, int> parse_viewer_options(int argc, char** argv) {
    ViewerOptions o;
    ViewSettings& s = o.settings;
    CLI::App app{
        "Interactive viewer of pixel-exact ray-traced shadows (needs a display; without one use "
        "gridshadow-render)."};
    std::string input, size = "1280x720", method = "twolevel", show = "image", channel = "cells",
                light, sun, screenshot;
    std::string shader_dir = GRIDSHADOW_SOURCE_DIR "/shaders";
    std::optional<uint32_t> budget;
    float cost_max = 0.0f;
    bool no_hud = false;
    app.add_option("INPUT", input, ".gsg, mesh (.obj .off .ply .stl), scene (.gltf .glb .fbx .dae .3ds ...) or scene file (.json); default: the teapot");
    ImportFlags import_flags;
    add_import_options(app, import_flags);
    app.add_option("--size", size, "Window size WxH")->capture_default_str();
    app.add_option("--method", method, "twolevel, uniform, brute, shadowmap, bvh or pcss (an area light's shadow map)")
        ->capture_default_str();
    app.add_option("--budget", budget, "twolevel: triangle budget per voxel (rebuilds a .gsg's grid)");
    app.add_option("--uniform-res", s.uniform_resolution, "uniform: cells per axis")->capture_default_str();
    app.add_option("--shadowmap-size", s.shadowmap_size, "shadowmap: resolution")->capture_default_str();
    app.add_option("--shadowmap-bias", s.shadowmap_bias, "shadowmap: depth bias")->capture_default_str();
    std::string shading = "smooth";
    app.add_option("--shading", shading, "flat or smooth (S toggles; the colour only, never the shadows)")
        ->capture_default_str()
        ->check(CLI::IsMember({"flat", "smooth"}));
    app.add_option("--light", light, "Point light position x,y,z (default: above and to the side)");
    app.add_option("--sun", sun, "Directional light: direction towards the light dx,dy,dz");
    std::string light_shape = "point";
    app.add_option("--light-shape", light_shape, "point, sphere or rect (a square facing the scene); sphere or rect with --sun: the sun")
        ->capture_default_str()
        ->check(CLI::IsMember({"point", "sphere", "rect"}));
    app.add_option("--light-size", s.light_size,
                   "Area light: the sphere's radius or the square's half side as a fraction of the casters' diagonal; the sun's "
                   "angular radius in radians")
        ->capture_default_str();
    app.add_option("--samples", s.samples, "Area light: samples per pixel per frame (1..64; the image accumulates while still)")
        ->capture_default_str();
    app.add_option("--show", show, "image, mask (raw shadow codes) or cost (traversal heatmap)")->capture_default_str();
    app.add_option("--cost-channel", channel, "cost heatmap: cells (visited) or triangles (tested)")->capture_default_str();
    app.add_option("--cost-max", cost_max, "cost heatmap: count at the top of the ramp (default 64 cells, 256 triangles)");
    app.add_option("--render-scale", s.render_scale, "Trace at this fraction of the window's resolution (0.05..1)")
        ->capture_default_str();
    app.add_flag("--grid", s.grid_overlay, "Draw the grid wireframe (coarse, sub-grid boxes, fine cells)");
    app.add_flag("--no-hud", no_hud, "Start with the HUD hidden (H toggles it)");
    app.add_option("--frames", o.frames, "Scripted: draw N frames, print statistics and exit");
    app.add_option("--screenshot", screenshot, "Scripted: write the last frame, HUD included, as PNG");
    app.add_option("--orbit", o.orbit_degrees, "Scripted: turn the camera DEGREES per frame");
    app.add_option("--light-path", o.light_degrees, "Scripted: move the light DEGREES of azimuth per frame");
    app.add_flag("--json", o.json, "Scripted: print the statistics as one JSON object");
    app.add_flag("--reload", o.reload, "Reload the shaders from --shader-dir after the first frame (what R does)");
    app.add_option("--shader-dir", shader_dir, "Where R reloads the shaders from")->capture_default_str();
    app.add_flag("--continuous", o.continuous, "Redraw every frame even when nothing changed (for comparison)");
    app.footer("Keys and mouse:\n" + key_bindings_text());
    if (const auto status = parse_command_line(app, argc, argv)) return *status;
    try {
        o.input = input.empty() ? std::filesystem::path(GRIDSHADOW_SOURCE_DIR "/meshes/teapot.obj")
                                : std::filesystem::path(input);
        o.shader_dir = shader_dir;
        if (std::sscanf(size.c_str(), "%dx%d", &o.width, &o.height) != 2 || o.width < 16 ||
            o.height < 16 || o.width > 16384 || o.height > 16384)
            throw InputError(fmt::format("--size: '{}' is not WxH within 16..16384", size));
        try {
            s.method = parse_method(method);
        } catch (const std::invalid_argument& e) {
            throw InputError(fmt::format("--method: {}", e.what()));
        }
        if (budget && *budget < 1) throw InputError("--budget: must be at least 1");
        o.budget = budget;
        s.shading = shading == "flat" ? Shading::flat : Shading::smooth;
        o.file = file_settings(import_flags);
        if (budget) s.budget = *budget;
        if (s.uniform_resolution < 1 || s.uniform_resolution > 1024)
            throw InputError("--uniform-res: must be 1..1024");
        if (s.shadowmap_size < 16 || s.shadowmap_size > 16384)
            throw InputError("--shadowmap-size: must be 16..16384");
        if (!std::isfinite(s.shadowmap_bias) || s.shadowmap_bias < 0.0f)
            throw InputError("--shadowmap-bias: must be a finite number >= 0");
        if (!light.empty() && !sun.empty()) throw InputError("--light and --sun: give one light, not both");
        s.light_shape = light_shape == "sphere" ? LightShape::sphere : (light_shape == "rect" ? LightShape::rect : LightShape::point);
        if (!(s.light_size > 0.0f && s.light_size <= 0.7f))
            throw InputError(fmt::format("--light-size: {} is outside (0, 0.7]", s.light_size));
        if (s.samples < 1 || s.samples > 64) throw InputError(fmt::format("--samples: {} is outside 1..64", s.samples));
        if (!light.empty()) o.light = Light{false, parse_vec3(light, "--light")};
        if (!sun.empty()) {
            o.light = Light{true, parse_vec3(sun, "--sun")};
            if (o.light->value == glm::vec3(0.0f)) throw InputError("--sun: the direction is zero");
        }
        if (show == "image") s.display = DisplayMode::image;
        else if (show == "mask") s.display = DisplayMode::mask;
        else if (show == "cost") s.display = DisplayMode::cost;
        else throw InputError(fmt::format("--show: '{}' is not image, mask or cost", show));
        if (channel == "cells") s.cost.channel = CostChannel::cells;
        else if (channel == "triangles") s.cost.channel = CostChannel::triangles;
        else throw InputError(fmt::format("--cost-channel: '{}' is not cells or triangles", channel));
        s.cost.max = cost_max > 0.0f ? cost_max : default_cost_max(s.cost.channel);
        s.hud = !no_hud;
        if (!(s.render_scale >= 0.05f && s.render_scale <= 1.0f))
            throw InputError("--render-scale: must be within 0.05..1");
        if (o.frames < 0) throw InputError("--frames: must be >= 0");
        if (!screenshot.empty() && o.frames == 0) throw InputError("--screenshot: needs --frames N");
        o.screenshot = screenshot;
        if (!std::isfinite(o.orbit_degrees) || !std::isfinite(o.light_degrees))
            throw InputError("--orbit, --light-path: must be finite");
        if (!std::filesystem::exists(o.input))
            throw InputError(fmt::format("{}: no such file", o.input.string()));
    } catch (const InputError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 1;
    }
    return o;
}

}  // namespace gridshadow::viewer
