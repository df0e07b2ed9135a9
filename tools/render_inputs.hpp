#pragma once
// What gridshadow-render and the viewer trace: a .gsg read as it is, or a mesh/scene file loaded
// and built in memory, with the grid each method needs.

#include <filesystem>
#include <optional>

#include "grid.hpp"
#include "grid_builder.hpp"
#include "shadow_renderer.hpp"
#include "view.hpp"

namespace gridshadow {

struct GridRequest {
    Method method = Method::twolevel;
    /// twolevel: rebuild with this budget (a .gsg keeps its own grid when unset).
    std::optional<uint32_t> budget;
    /// uniform: cells per axis.
    int uniform_resolution = 32;
    BuildOptions build;
};

struct PreparedScene {
    GridScene gs;
    /// Bounds of the casters (what the default camera and light frame).
    Bounds casters;
    double build_seconds = 0.0;
    bool from_gsg = false;
};


/// Loads `input` (.gsg, mesh or scene file) and builds the grid `request.method` traces.
/// Throws InputError.
[[nodiscard]] PreparedScene prepare_scene(const std::filesystem::path& input, const GridRequest& request);

/// Rebuilds the grid of `prepared` for another method or budget (the scene stays).
void rebuild_grid(PreparedScene& prepared, const GridRequest& request);

}  // namespace gridshadow
