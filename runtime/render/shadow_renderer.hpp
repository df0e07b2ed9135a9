#pragma once
// The offscreen shadow renderer: a G-buffer pass (which triangle is visible where), an optional
// shadow-map pass, and a full-screen shading pass that finds each pixel's visible point on its
// view ray and traces one shadow ray from it.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "grid.hpp"
#include "prepass.hpp"
#include "scene_packing.hpp"
#include "view.hpp"
#include "walk_variant.hpp"

namespace gridshadow {

class ShaderProgram;

/// twolevel, uniform and brute trace rays through a grid (the caller builds the grid the method
/// needs: two-level, one-level, one cell); shadowmap is the conventional depth comparison.
enum class Method { twolevel, uniform, brute, shadowmap };

[[nodiscard]] std::string_view method_name(Method m);
/// Throws std::invalid_argument naming the valid methods.
[[nodiscard]] Method parse_method(const std::string& name);

/// A caller's frame in place of the G-buffer pass (ShadowMask): the view as the caller's matrix,
/// the surface as the caller's textures (GL_TEXTURE_2D, width x height).
struct ExternalFrame {
    glm::mat4 world_from_clip{1.0f};  ///< inverse of the caller's view-projection (perspective)
    unsigned triangle_texture = 0;    ///< R32I grid ids, -1 where none; 0: the depth alone
    unsigned depth_texture = 0;       ///< window depth in [0, 1]; read only without ids
    unsigned normal_texture = 0;      ///< optional, with the depth alone: geometric normals
    float depth_quantum = 0.0f;       ///< the depth texture's step (2^-24 for 24 bits); 0: float
    /// The view rays, where the caller has them; default view_rays(world_from_clip, ...).
    std::optional<ViewRays> rays;
};

struct RenderSettings {
    int width = 1024;
    int height = 1024;
    Camera camera;
    Light light;
    Method method = Method::twolevel;
    int shadowmap_size = 2048;
    /// Depth bias of the shadow map, in [0,1] depth units.
    float shadowmap_bias = 0.002f;
    /// The walk: "skip what the scene does not need" (each switch off only for the ablation),
    /// resuming cut walks where the driver caps loops (off: cut walks are holes), per-pixel cost
    /// counters, the timing floor (trace off: every shadow ray untraced, the rest of the frame as
    /// it is), the tests' emulated loop cap. Decided into the frame's variant by decide_walk().
    WalkRequest walk;
    bool skip_facing_away = true;  ///< pixels facing away from the light trace no ray
    /// A pre-pass answers the pixels that need no walk (no geometry, facing away, a ray that
    /// misses the grid box or, with walk.focus, the focus box) and the tracing pass runs only on
    /// the rest (stencil test).
    Prepass prepass = Prepass::automatic;
    /// Read shaders from here instead of the embedded copies (viewer reload).
    std::optional<std::filesystem::path> shader_dir;
    /// Called with the shading program bound, after the scene's textures, before each draw:
    /// binds what replacement shaders from shader_dir need (tests' variants).
    std::function<void(const ShaderProgram&, const PackedScene&)> extra_bindings;
    /// The caller's frame instead of the G-buffer pass; `camera` is then ignored and the view
    /// comes from its matrix (view_rays).
    std::optional<ExternalFrame> external;
};

/// Read-back of one frame; every image is row-major with row 0 the TOP row.
struct FrameImages {
    int width = 0, height = 0;
    std::vector<uint8_t> rgba;       ///< W*H*4
    std::vector<int32_t> triangle;   ///< W*H, -1 where no geometry
    /// W*H: 0 lit, 1 shadowed, 2 facing away, 3 unfinished (a loop cap cut the walk and no
    /// resume pass finished it: loop_cap.hpp), 255 none
    std::vector<uint8_t> shadow;
    std::vector<float> position;     ///< W*H*3 world position, NaN where no geometry
    /// W*H*4: the shadow ray traced from each pixel, origin xyz and t_max (the segment is
    /// origin + t dir, t in [0, t_max]; dir = light - origin in float for a point light, the
    /// light's direction for a sun), NaN where no ray was traced. Read with the positions.
    std::vector<float> ray;
    std::vector<uint32_t> cost;      ///< W*H*2 (cells visited, triangles tested) with counters
};

class ShadowRenderer {
public:
    /// Needs a current GL context. `gs` holds the scene and the grid the method traces.
    ShadowRenderer(const GridScene& gs, const TextureLimits& limits, const RenderSettings& settings);
    ~ShadowRenderer();
    ShadowRenderer(const ShadowRenderer&) = delete;
    ShadowRenderer& operator=(const ShadowRenderer&) = delete;

    /// Renders one frame; returns its GPU time in milliseconds (timer query). With
    /// `record_positions` the frame also stores each pixel's visible point and the shadow ray
    /// it traced for read_back(true); frames that are only shown or timed skip that store.
    double render(bool record_positions = false);
    /// The last frame's images. `positions` also reads the world positions (for --dump): the
    /// frame must have been rendered with record_positions, else std::logic_error.
    [[nodiscard]] FrameImages read_back(bool positions) const;

    /// Camera and light can change between frames without rebuilding anything.
    void set_view(const Camera& camera, const Light& light);
    /// The caller's frame for the next render(), of the kind (ids, depth alone, normals) the
    /// renderer was built for (std::logic_error otherwise).
    void set_external(const ExternalFrame& frame, const Light& light);
    [[nodiscard]] const RenderSettings& settings() const;

    /// The last frame's targets (GL_TEXTURE_2D), for display: RGBA8 colour, R8UI shadow code,
    /// RG32UI cost (0 without walk.counters).
    [[nodiscard]] unsigned color_texture() const;
    [[nodiscard]] unsigned shadow_texture() const;
    [[nodiscard]] unsigned cost_texture() const;
    /// The G-buffer of the last frame: R32I triangle ids and DEPTH32F depth (what a caller's
    /// deferred renderer would hold; the tests hand them to ShadowMask).
    [[nodiscard]] unsigned triangle_texture() const;
    [[nodiscard]] unsigned depth_texture() const;

    [[nodiscard]] const PackedScene& packed() const;
    /// The walk's variant the frame's shaders were built with (its switches(): the CPU mirror's).
    [[nodiscard]] const WalkVariant& walk() const;
    /// Whether frames draw the pre-pass (prepass.hpp) before the tracing pass.
    [[nodiscard]] bool uses_prepass() const;
    /// Resume passes the last frame drew (loop_cap.hpp); 0 where the scene needs none.
    [[nodiscard]] int last_resume_passes() const;
    /// Pixels of the last frame whose walks a loop cap cut and no resume pass finished (answer
    /// code 3: unfinished), counted on the GPU; 0 where the shaders are not resumable.
    [[nodiscard]] unsigned last_unfinished_pixels() const;
    /// The most resume passes a frame may draw (0: the shaders are not resumable).
    [[nodiscard]] int max_resume_passes() const;
    /// Texture pages and bytes of the packed scene (plus the shadow map for that method).
    [[nodiscard]] int texture_pages() const;
    [[nodiscard]] int64_t texture_bytes() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// The walk a frame of `settings` asks for (walk_variant.hpp).
[[nodiscard]] WalkRequest walk_request(const RenderSettings& settings);

/// A grid of one cell listing every caster: what `brute` traces (a plain loop, no walk).
[[nodiscard]] TwoLevelGrid single_cell_grid(const SceneGeometry& scene);

}  // namespace gridshadow
