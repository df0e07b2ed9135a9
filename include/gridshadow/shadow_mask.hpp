#pragma once
/// \file
/// The shadow-mask pass for deferred renderers: from the caller's G-buffer (triangle ids, or the
/// depth alone) and its inverse view-projection, one R8 texture of the caller's size, 1 lit and
/// 0 shadowed. Unlike the shader include it runs passes of its own, so it also continues walks a
/// driver's loop cap cut (docs/design.md §6). Component `gridshadow::runtime`.

#include <memory>
#include <optional>

#include <glm/mat4x4.hpp>

#include <gridshadow/gpu_grid.hpp>
#include <gridshadow/view.hpp>

namespace gridshadow {

class ShadowGrid;
class ShadowRenderer;

/// The caller's frame: GL_TEXTURE_2D textures of width x height in the caller's context, each
/// complete (a render target without mipmaps needs a GL_NEAREST or GL_LINEAR min filter: an
/// incomplete texture reads as zeros).
struct MaskInputs {
    int width = 0, height = 0;
    /// Inverse of the caller's view-projection (a perspective view).
    glm::mat4 world_from_clip{1.0f};
    /// The view rays to shade along, where the caller has them from gridshadow's Camera
    /// (`{camera.eye, camera.pixel_rays(width, height)}`): the answers are then
    /// gridshadow-render's bit for bit. Default: view_rays(world_from_clip, width, height),
    /// the same view rounded differently.
    std::optional<ViewRays> rays;
    /// R32I: each pixel's triangle id in the grid (the caller's gl_PrimitiveID plus the draw's
    /// first triangle), -1 where no geometry. With it the mask is exact, as gridshadow-render:
    /// outside the surface band of 8 ulps of the scene's largest coordinate. 0: the depth alone.
    unsigned triangle_texture = 0;
    /// The caller's depth (window depth in [0, 1], 1 where no geometry), read without ids: the
    /// point is reconstructed from it and moved towards the eye by the depth's own error bound, so
    /// its band is that reach (four depth steps either side, reprojected), not the 8 ulps of the
    /// exact paths: a shadow boundary within it can be missed (docs/api.md, "Exactness").
    unsigned depth_texture = 0;
    /// Bits of a fixed-point depth texture (16, 24, 32); 0 for a floating-point one.
    int depth_bits = 0;
    /// Optional with the depth alone: geometric normals (RGB float, any sign), for the facing
    /// rule; without them every pixel is traced.
    unsigned normal_texture = 0;
};

/// A mask pass for one grid in the caller's context (current whenever a member is called).
/// GL state: render() restores the framebuffer bindings, viewport, current program, vertex array,
/// active texture unit, the texture bindings of units 0..7, the depth, stencil, blend, scissor
/// and cull enables, the stencil function, operations and write mask (front face, set back for
/// both), the depth function and write mask, the colour mask, and image unit 0 and atomic
/// counter binding 0 (which the resume passes use).
class ShadowMask {
public:
    /// Throws std::runtime_error where the context is older than 4.5.
    ShadowMask(const ShadowGrid& grid, const GetProcAddress& get_proc_address);
    ~ShadowMask();
    ShadowMask(ShadowMask&&) noexcept;
    ShadowMask& operator=(ShadowMask&&) noexcept;
    ShadowMask(const ShadowMask&) = delete;
    ShadowMask& operator=(const ShadowMask&) = delete;

    /// Writes `mask_texture` (GL_TEXTURE_2D, R8, width x height): 1 lit (and where there is no
    /// geometry), 0 shadowed or facing away from the light, 0.5 where a walk stayed unfinished
    /// (last_unfinished_pixels()). Throws std::runtime_error with one line naming the field for a
    /// missing texture, one that is not a GL_TEXTURE_2D of width x height, or one of another
    /// format (ids R32I; depth a depth format; normals RGB(A)16F/32F; the mask R8), and for an
    /// area light (Light::is_area(): its soft shadows are ShadowRenderer's).
    void render(const MaskInputs& inputs, const Light& light, unsigned mask_texture);

    /// Resume passes and unfinished pixels of the last render().
    [[nodiscard]] int last_resume_passes() const;
    [[nodiscard]] unsigned last_unfinished_pixels() const;

    /// The library's own view of the last frame (internal headers), for its tests and tools.
    [[nodiscard]] const ShadowRenderer& renderer() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace gridshadow
