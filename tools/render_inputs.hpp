#pragma once
// What gridshadow-render and the viewer trace: a .gsg read as it is, or a mesh/scene file loaded
// and built, with the grid each method needs. Built on the public API alone.

#include <cstdint>
#include <filesystem>
#include <optional>

#include <gridshadow/build.hpp>
#include <gridshadow/render_settings.hpp>
#include <gridshadow/shadow_grid.hpp>

namespace gridshadow {

struct GridRequest {
    Method method = Method::twolevel;
    /// twolevel: rebuild with this budget (a .gsg keeps its own grid when unset).
    std::optional<uint32_t> budget;
    /// uniform: cells per axis.
    int uniform_resolution = 32;
    /// How a mesh or scene file becomes a scene (its up axis, the ground plane).
    FileSettings file;
    /// The rest of the build (memory limit, coarse density, progress); grid_settings() sets the
    /// method's kind of grid and budget on it.
    BuildSettings build;
};

/// The BuildSettings of the grid `request.method` traces: two-level (with the request's budget
/// or the default), uniform, or one cell (brute, and shadowmap, which traces nothing but still
/// draws the scene).
[[nodiscard]] BuildSettings grid_settings(const GridRequest& request);

struct PreparedScene {
    ShadowGrid grid;
    bool from_gsg = false;
    /// The library's own view of the scene and grid (internal headers), for the tests and the
    /// viewer's overlays.
    [[nodiscard]] const GridScene& gs() const { return grid.data(); }
};

/// Loads `input` (.gsg, mesh or scene file) and builds the grid `request.method` traces.
/// Throws InputError.
[[nodiscard]] PreparedScene prepare_scene(const std::filesystem::path& input, const GridRequest& request);

/// Rebuilds the grid of `prepared` for another method or budget (the scene stays).
void rebuild_grid(PreparedScene& prepared, const GridRequest& request);

}  // namespace gridshadow
