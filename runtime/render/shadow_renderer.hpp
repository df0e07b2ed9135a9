#pragma once
// The renderer's internal side (<gridshadow/shadow_renderer.hpp> is the public one): the caller's
// frame in place of the G-buffer pass (what ShadowMask draws) and the tests' extra bindings for
// replacement shaders.

#include <functional>
#include <optional>

#include <gridshadow/shadow_renderer.hpp>

#include "grid.hpp"
#include "view.hpp"

namespace gridshadow {

class ShaderProgram;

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

/// What only the library's own passes and tests ask of a ShadowRenderer.
struct RenderHooks {
    /// Called with the shading program bound, after the scene's textures, before each draw:
    /// binds what replacement shaders from RenderSettings::shader_dir need (tests' variants).
    std::function<void(const ShaderProgram&, const PackedScene&)> extra_bindings;
    /// The caller's frame instead of the G-buffer pass; the camera is then ignored and the view
    /// comes from its matrix (view_rays).
    std::optional<ExternalFrame> external;
};

/// The walk a frame of `settings` asks for (walk_variant.hpp).
[[nodiscard]] WalkRequest walk_request(const RenderSettings& settings);

}  // namespace gridshadow
