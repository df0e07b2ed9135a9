#pragma once
// What the person watching has chosen: method and its parameters, what is shown. The command
// line sets the first values, the HUD and the keys change them, the app turns changes into grid
// rebuilds and renderer re-creations.

#include <cstdint>

#include <gridshadow/shadow_renderer.hpp>

#include "grid_overlay.hpp"
#include "image_display.hpp"

namespace gridshadow::viewer {

/// Where an area light's image stops accumulating: converged well past what the eye tells apart.
inline constexpr int kMaxAccumulatedSamples = 4096;

struct ViewSettings {
    Method method = Method::twolevel;
    /// twolevel: triangle budget per voxel of the grid to trace.
    uint32_t budget = 32;
    /// uniform: cells per axis.
    int uniform_resolution = 32;
    int shadowmap_size = 2048;
    float shadowmap_bias = 0.002f;
    /// The colour's shading (the shadows are the same either way).
    Shading shading = Shading::smooth;
    DisplayMode display = DisplayMode::image;
    CostScale cost;
    bool grid_overlay = false;
    GridOverlayOptions grid;
    bool hud = true;
    /// Traced resolution as a fraction of the window's (the display stretches it), so that a
    /// CPU renderer stays interactive on a large window.
    float render_scale = 1.0f;
    /// The light's shape: point, sphere or rect (a square facing the scene's centre); a
    /// directional light of any shape but point is the sun. Its size: the sphere's radius, the
    /// square's half side, as a fraction of the casters' diagonal; the sun's angular radius in
    /// radians. An area light's image accumulates `samples` more samples a frame while nothing
    /// changes, up to kMaxAccumulatedSamples.
    LightShape light_shape = LightShape::point;
    float light_size = 0.05f;
    int samples = 4;
    bool operator==(const ViewSettings&) const = default;
};

}  // namespace gridshadow::viewer
