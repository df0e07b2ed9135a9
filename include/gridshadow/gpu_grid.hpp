#pragma once
/// \file
/// A ShadowGrid uploaded into the caller's own GL context, for the caller's own shaders: the
/// GLSL to include and the binding of its textures and uniforms to the caller's program.
/// Component `gridshadow::runtime`.
///
/// The caller's shader (GLSL 4.00 or later) puts glsl() right after its `#version` line and
/// calls, from any fragment or compute stage:
///
///     bool  gs_occluded(vec3 origin, vec3 dir, float t_max, int exclude_id);
///     int   gs_occlusion(vec3 origin, vec3 dir, float t_max, int exclude_id);  // 1, 0, -1 unknown
///     float gs_shadow(vec3 p, vec3 geometric_normal, int triangle_id, vec3 light, bool directional);
///
/// before each draw that uses them, `bind(program)`. gs_shadow, with an interpolated position or
/// with gs_view_ray_point's, is exact against CGAL's predicates outside the surface band of 8 ulps
/// of the scene's largest coordinate (its origins lie within 3.74 ulps of their point's magnitude
/// of the exact plane, plus twice the stored normal's tilt); gs_occluded is exact for the segment
/// given, within the ray band of 4 ulps at its origin. docs/api.md has the walkthrough, the id
/// rule and each function's exactness contract; docs/accuracy.md the measured band per path.

#include <cstddef>
#include <functional>
#include <memory>
#include <string>

#include <gridshadow/proc_address.hpp>

namespace gridshadow {

class ShadowGrid;


struct GpuGridOptions {
    /// The four textures go on units first_texture_unit .. first_texture_unit + 3.
    int first_texture_unit = 12;
    /// Largest texture side the packing may use (0: the context's GL_MAX_TEXTURE_SIZE): the
    /// arrays are split into pages that fit.
    int max_texture_size = 0;
    /// > 0: every walk stops after this many loop iterations, as a driver's loop cap would
    /// stop it, so a renderer can test how it shows "unknown" answers on any driver.
    int emulate_loop_cap = 0;
};

/// The grid's textures in the context current at construction (it must stay current, or be
/// current again, whenever a member is called; destroy it while its context is current).
/// Needs GL 4.1 (glProgramUniform). Two GpuGrids in one context are independent.
///
/// GL state: construction creates textures and buffer objects and restores every binding it
/// touches (active unit, the texture and buffer targets, unpack state); bind() changes the
/// texture bindings of its four units and the program's gs_* uniforms, and nothing else.
class GpuGrid {
public:
    /// Uploads `grid`. Throws std::runtime_error with one line where the context is older than
    /// 4.1 or the texture units are out of range.
    GpuGrid(const ShadowGrid& grid, const GetProcAddress& get_proc_address, const GpuGridOptions& options = {});
    ~GpuGrid();
    GpuGrid(GpuGrid&&) noexcept;
    GpuGrid& operator=(GpuGrid&&) noexcept;
    GpuGrid(const GpuGrid&) = delete;
    GpuGrid& operator=(const GpuGrid&) = delete;

    /// GLSL to insert after the caller's `#version` line: defines (GS_*), samplers and uniforms
    /// (gs_*), the walk and the two functions. Besides gs_ and GS_ names it defines the walk's
    /// own identifiers, listed in docs/api.md.
    [[nodiscard]] const std::string& glsl() const;

    /// Binds the textures to their units and sets the include's uniforms on `program` (a program
    /// linked from a shader that includes glsl(); it need not be current). Throws
    /// std::runtime_error where `program` is not a program.
    void bind(unsigned program) const;

    [[nodiscard]] int first_texture_unit() const;
    /// True where this driver caps shader loops (llvmpipe: 65,535 iterations) and the grid's
    /// walks can get that long: an include cannot resume a cut walk, so there gs_occlusion answers
    /// -1 (unknown), gs_occluded true and gs_shadow 0.5 — never a silent hole. The mask pass
    /// (shadow_mask.hpp) resumes such walks instead.
    [[nodiscard]] bool may_cut_walks() const;
    /// Texture units used, from first_texture_unit().
    static constexpr int kTextureUnits = 4;
    /// Bytes of GPU memory the grid's textures take.
    [[nodiscard]] std::size_t gpu_bytes() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace gridshadow
