#pragma once
/// \file
/// gridshadow's own offscreen renderer: the frame gridshadow-render writes, gridshadow-view shows
/// and gridshadow-bench times. A G-buffer pass finds which triangle each pixel sees, a
/// full-screen pass puts the visible point on the pixel's view ray and traces one shadow ray from
/// it, and the frame comes back as images. Component `gridshadow::runtime`.
///
/// It owns its frame and the GL state while it draws (framebuffers, programs, texture units 0 ..
/// 7): give it a context of its own (create_context) or restore your state after render(). A
/// renderer that draws its own frame adds the shadows with GpuGrid (the shader include) or
/// ShadowMask (the deferred pass) instead; both are guests in the caller's context.
#include <cstdint>
#include <memory>
#include <vector>

#include <gridshadow/gpu_grid.hpp>
#include <gridshadow/render_settings.hpp>
#include <gridshadow/shadow_grid.hpp>

namespace gridshadow {

// The library's own types (internal headers), named only by its tests' entry points below.
struct ExternalFrame;

struct PackedScene;
struct RenderHooks;
struct TextureLimits;
struct WalkVariant;

/// What the beam test (RenderSettings::beam_test) found for a pixel of an area light's frame.
enum class BeamClass : uint32_t {
    lit = 1,       ///< no caster meets the beam: every sample unblocked, none traced
    shadowed = 2,  ///< one caster's triangle covers the whole beam: every sample blocked, none traced
    sampled = 3,   ///< the samples were traced
};

/// Read-back of one frame; every image is row-major with row 0 the TOP row.
struct FrameImages {
    int width = 0, height = 0;
    std::vector<uint8_t> rgba;      ///< W*H*4: the shaded frame
    std::vector<int32_t> triangle;  ///< W*H: the visible triangle's id, -1 where no geometry
    /// W*H: 0 lit, 1 shadowed, 2 facing away, 3 unfinished (a driver's loop cap cut the walk
    /// and no resume pass finished it), 4 penumbra (an area light's samples, some blocked, some
    /// not), 255 no geometry.
    std::vector<uint8_t> shadow;
    /// An area light, W*H*4: (unblocked samples, beam class, bits of samples 0 .. 31, bits of
    /// samples 32 .. 63; bit k set: sample first_sample + k unblocked). Beam class 0 where no
    /// sample was due (no geometry, facing away), else BeamClass.
    std::vector<uint32_t> samples;
    /// An area light, W*H*4 (read_back(true)): the segment of each pixel's first sample of the
    /// frame where its samples were traced (dir xyz, t_max; from the origin in `ray`), NaN where
    /// none were (no geometry, facing away, answered by the beam test).
    std::vector<float> sample_ray;
    std::vector<float> position;  ///< W*H*3 visible point (read_back(true)), NaN where none
    /// W*H*4 (read_back(true)): the shadow ray traced from each pixel, origin xyz and t_max (the
    /// segment is origin + t dir, t in [0, t_max]; dir = light - origin in float for a point
    /// light, the light's direction for a sun), NaN where no ray was traced.
    std::vector<float> ray;
    std::vector<uint32_t> cost;  ///< W*H*2 (cells visited, triangles tested) with walk.counters
};

class ShadowRenderer {
public:
    /// Uploads `grid` (it must be the grid settings.method traces: build.hpp) into the context
    /// current now, whose entry points `get_proc_address` gives (empty: those a GlContext of
    /// create_context loaded). `max_texture_size` > 0 lowers the texture side the packing may
    /// use below the context's. Throws TextureLimitError where the grid does not fit the
    /// context's textures, ShaderBuildError where a shader does not build on the driver,
    /// std::runtime_error for other GL failures.
    ShadowRenderer(const ShadowGrid& grid, const GetProcAddress& get_proc_address, const RenderSettings& settings,
                   int max_texture_size = 0);
    ~ShadowRenderer();
    ShadowRenderer(const ShadowRenderer&) = delete;
    ShadowRenderer& operator=(const ShadowRenderer&) = delete;

    /// Renders one frame; returns its GPU time in milliseconds (timer query). With
    /// `record_positions` the frame also stores each pixel's visible point and shadow ray for
    /// read_back(true); frames that are only shown or timed skip that store.
    double render(bool record_positions = false);
    /// The last frame's images. `positions` also reads the visible points and rays: the frame
    /// must have been rendered with record_positions, else std::logic_error.
    [[nodiscard]] FrameImages read_back(bool positions) const;

    /// Camera and light can change between frames without rebuilding anything.
    void set_view(const Camera& camera, const Light& light);
    [[nodiscard]] const RenderSettings& settings() const;
    /// An area light: the next frame takes samples first_sample .. first_sample + samples - 1 of
    /// each pixel's sequence (RenderSettings::first_sample), so frames can accumulate.
    void set_first_sample(int first_sample);

    /// The last frame's targets (GL_TEXTURE_2D), for display: RGBA8 colour, R8UI shadow code
    /// (FrameImages::shadow's), RG32UI cost (0 without walk.counters).
    [[nodiscard]] unsigned color_texture() const;
    [[nodiscard]] unsigned shadow_texture() const;
    [[nodiscard]] unsigned cost_texture() const;
    /// The G-buffer of the last frame: R32I triangle ids and DEPTH32F depth (what a deferred
    /// renderer holds: ShadowMask takes them).
    [[nodiscard]] unsigned triangle_texture() const;
    [[nodiscard]] unsigned depth_texture() const;

    /// Whether frames draw the pre-pass before the tracing pass (RenderSettings::prepass).
    [[nodiscard]] bool uses_prepass() const;
    /// Big casters the pre-pass tests for rays that miss the scene's focus box; 0: no focus test.
    [[nodiscard]] int focus_big_casters() const;
    /// Resume passes the last frame drew; 0 where the driver's loop cap cuts no walk.
    [[nodiscard]] int last_resume_passes() const;
    /// The most resume passes a frame may draw (0: the shaders are not resumable).
    [[nodiscard]] int max_resume_passes() const;
    /// Pixels of the last frame whose walks a loop cap cut and no resume pass finished (shadow
    /// code 3), counted on the GPU; 0 where the shaders are not resumable.
    [[nodiscard]] unsigned last_unfinished_pixels() const;
    /// The largest texture side the packing used (the context's, or the constructor's lower one).
    [[nodiscard]] int max_texture_size() const;
    /// Texture pages and bytes of the packed scene (plus the shadow map for that method).
    [[nodiscard]] int texture_pages() const;
    [[nodiscard]] int64_t texture_bytes() const;

    /// The library's own entry points (internal headers), for its tests and ShadowMask: a scene
    /// and grid as its internal types, explicit texture limits, the hooks of RenderHooks.
    ShadowRenderer(const GridScene& gs, const TextureLimits& limits, const RenderSettings& settings,
                   const RenderHooks* hooks = nullptr);
    /// The caller's frame for the next render(), of the kind the hooks built the renderer for.
    void set_external(const ExternalFrame& frame, const Light& light);
    [[nodiscard]] const PackedScene& packed() const;
    /// The walk's variant the shaders were built with (its switches() are the CPU mirror's).
    [[nodiscard]] const WalkVariant& walk() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace gridshadow
