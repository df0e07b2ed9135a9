#pragma once
/// \file
/// What one frame of gridshadow's own renderer (<gridshadow/shadow_renderer.hpp>) draws: its
/// size, view, light, how it traces, and the switches of the walk. Component
/// `gridshadow::runtime`. The defaults are the product; every switch that turns work off exists
/// to measure what that work saves (the bench's ablation) and is documented in docs/api.md.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include <gridshadow/view.hpp>

namespace gridshadow {

/// How a frame finds its shadows. twolevel, uniform and brute trace rays through the grid they
/// are given (a two-level grid, a one-level grid, one cell listing every caster: the
/// BuildSettings of <gridshadow/build.hpp> say which); bvh traces them through a BVH over the
/// same casters (BuildSettings::bvh), the peer most GPU ray tracing in GLSL uses, with the same
/// exact triangle test; shadowmap is the conventional depth comparison, for comparison; pcss is
/// percentage-closer soft shadows on that shadow map (an area light's peer: a blocker search, then
/// a filtered comparison as wide as the light makes the penumbra).
enum class Method { twolevel, uniform, brute, shadowmap, bvh, pcss };

/// Whether `m` draws a shadow map (shadowmap, pcss) instead of tracing rays.
[[nodiscard]] constexpr bool uses_shadow_map(Method m) { return m == Method::shadowmap || m == Method::pcss; }

/// "twolevel", "uniform", "brute", "shadowmap", "bvh" or "pcss".
[[nodiscard]] std::string_view method_name(Method m);
/// Parses a method_name(). Throws std::invalid_argument naming the valid methods.
[[nodiscard]] Method parse_method(const std::string& name);

/// When a frame draws the pre-pass: a cheap full-screen pass that answers the pixels needing no
/// walk (no geometry, facing away, a ray that misses the grid box or the focus box) so that the
/// tracing pass runs only on the rest (docs/design.md §3).
enum class Prepass {
    automatic,  ///< where it can pay: a walk to clip, and geometry beyond the grid or focus box
    always,
    never,
};

/// How the frame's colour is shaded; the shadows are the same either way (they are traced from
/// the geometric triangles).
enum class Shading {
    flat,    ///< every triangle with its geometric normal
    smooth,  ///< per-corner normals averaged across edges flatter than the crease angle
};

/// What a frame asks of the walk beyond what the grid decides: everything on by default.
struct WalkRequest {
    bool clip_to_grid = true;      ///< stop the walk where the segment leaves the grid box
    bool skip_empty_cells = true;  ///< empty cells fetch no references
    bool jump_empty_space = true;  ///< jump through empty space where the grid carries the reach
    /// The grid's own variant (no fine code without sub-grids, a plain loop for one cell); false:
    /// the general two-level code everywhere.
    bool specialize = true;
    /// The pre-pass's focus test, where the scene has a focus box (a few big casters, the rest in
    /// a small box): rays that miss the box are answered by the big casters alone.
    bool focus = true;
    /// Resume passes where the driver's loop cap can cut walks (off: cut walks are holes).
    bool resume = true;
    /// Without resuming (the shader include): walks the cap can cut still notice it and answer
    /// "unknown" instead of a silent hole.
    bool notice_cuts = false;
    /// Per-pixel counters: cells visited and triangles tested (FrameImages::cost).
    bool counters = false;
    /// false: the walk compiled out, every shadow ray untraced: the rest of the frame's cost.
    bool trace = true;
    /// Tests: every walk stops after this many iterations, as a driver's loop cap would.
    int emulate_loop_cap = 0;
    /// Walks one pixel makes (an area light's samples): where together they may reach a driver's
    /// loop cap, cut walks are noticed (unfinished pixels, never holes); they are not resumed.
    int walks_per_pixel = 1;
};

/// One frame of ShadowRenderer.
struct RenderSettings {
    int width = 1024;
    int height = 1024;
    Camera camera;
    Light light;
    /// An area light (Light::is_area()): samples per pixel, 1 .. 1024, from sample `first_sample`
    /// of each pixel's sequence on (a later frame with first_sample += samples takes the next
    /// ones: an image accumulates). Point and directional lights take one ray, whatever this says.
    int samples = 16;
    int first_sample = 0;
    /// An area light: test each pixel's whole beam before sampling it (docs/design.md §9); off:
    /// every pixel facing the light samples.
    bool beam_test = true;
    Method method = Method::twolevel;
    /// shadowmap, pcss: the map's side in texels and its depth bias in [0, 1] depth units (pcss takes
    /// `samples` taps for its blocker search and as many for its filter).
    int shadowmap_size = 2048;
    float shadowmap_bias = 0.002f;
    WalkRequest walk;
    /// Pixels facing away from the light trace no ray (they are in their own shadow).
    bool skip_facing_away = true;
    Shading shading = Shading::smooth;
    /// smooth: edges whose faces meet at more than this many degrees stay sharp.
    float crease_degrees = 60.0f;
    /// smooth: soften the shading where the geometric face turns from the light (the shadow
    /// terminator; Chiang, Li and Burley 2019), so facets do not show along it.
    bool terminator_fix = true;
    Prepass prepass = Prepass::automatic;
    /// Read the shaders from this directory instead of the copies built into the library (the
    /// viewer's live reload; a directory holding the files of the installed share/gridshadow/shaders).
    std::optional<std::filesystem::path> shader_dir;
};

}  // namespace gridshadow
