#pragma once
// The library's two paths timed beside the tools' frame (docs/api.md): a caller's forward
// renderer calling gs_shadow from its own shader, and a caller's G-buffer fed to ShadowMask.

#include <nlohmann/json.hpp>

#include <gridshadow/gpu_grid.hpp>

#include "grid.hpp"
#include "shadow_renderer.hpp"

namespace gridshadow {

/// Frame milliseconds (medians of `frames` each) of three renderers alive together, frames
/// alternating: the tools' frame (`settings`), "embed" (a depth pre-pass, then one shading draw
/// at equal depth whose fragment shader calls gs_shadow at the tools' view-ray points), and
/// "mask" (a caller's G-buffer draw of ids and depth, then ShadowMask::render with the Camera's
/// rays). Each time is the wall clock of the whole path, rasterization included, the GPU finished
/// before and after; each shadow is compared with the tools' frame pixel by pixel (lit or not).
/// Also the mask from the depth alone judged by the exact checker against the true triangles
/// (`depth_holes`, `depth_acne`, `depth_self_hits`: rays stopped by their own triangle), and the
/// include's pixels whose walk the loop cap cut (`embed_unknown`, gs_shadow's 0.5; only where
/// `embed_may_cut`).
[[nodiscard]] nlohmann::json library_paths(const ShadowGrid& grid, const RenderSettings& settings, int frames,
                                           const GetProcAddress& get_proc_address);

}  // namespace gridshadow
