#pragma once
// CPU side of the texture packing (docs/design.md §5): the grid and triangle arrays as texel words
// with their layouts, and the #define block the shaders need, generated here so the two sides
// cannot drift. The GL upload (scene_textures) copies these words verbatim.

#include <cstdint>
#include <string>
#include <vector>

#include "grid.hpp"
#include "texture_layout.hpp"

namespace gridshadow {

/// Texel formats the packed arrays use.
enum class TexelFormat : uint8_t { r32ui, rg32ui, rgba32ui, rgba32f };

[[nodiscard]] int texel_components(TexelFormat f);

struct PackedArray {
    std::string name;  ///< GLSL name stem: CELLS, SUBGRIDS, NODES, REF_TRIS, TRIS (sampler gs_<name>)
    TexelFormat format = TexelFormat::r32ui;
    TextureLayout layout;
    /// texels * components 32-bit words (float arrays hold float bits), padded with zeros to
    /// fill the layout's last page.
    std::vector<uint32_t> words;
};

/// Share of empty coarse cells from which a grid with sub-grids passes them in a loop of their own.
inline constexpr double kSkipEmptyCoarseFraction = 0.5;

/// Shader variants a packed scene asks for.
struct TraceVariant {
    /// The BVH peer's walk (bvh_traverse.glsl) over the scene's BVH instead of the grid's.
    bool bvh = false;
    bool single_cell = false;  ///< the whole scene is one cell: a plain loop, no DDA
    bool has_fine = false;     ///< the grid has sub-grids
    /// Empty coarse cells are passed in a loop of their own: always without sub-grids, with them
    /// where at least kSkipEmptyCoarseFraction of the coarse cells are empty (scene_packing.cpp).
    bool skip_empty_coarse = false;
    /// The walk jumps through empty space (the grid carries empty_reach: where it pays).
    bool jump_empty = false;
    /// Resume passes a frame may need where the driver caps loops (loop_cap.hpp): 0 where no
    /// walk can reach the cap, else the shaders record cut walks (GS_RESUMABLE).
    int resume_passes = 0;
    /// The driver's loop cap those passes are for (TextureLimits::loop_cap; 0: none).
    int loop_cap = 0;
    /// Big casters the pre-pass tests for rays that miss the focus box (focus_box.hpp); 0: no
    /// focus box, the pre-pass answers only rays that miss the grid box.
    int focus_big = 0;
};

struct PackedScene {
    /// ref_tris: per reference (each triangle a leaf cell or shared list lists), the triangle
    /// itself, so the walk reads a cell's triangles contiguously (docs/design.md §8: an indirection
    /// from reference to triangle costs more per test than a direct read). tris: every triangle's
    /// plane and anchor by id (triangle_plane(), triangle_anchor(): texels 2 id and 2 id + 1), for
    /// the visible point, its normal and its origin's offset.
    PackedArray cells, subgrids, ref_tris, tris;
    /// The most a triangle strays from its plane texel (plane_stray), over the triangles whose
    /// texel another triangle shares: the beam test passes a caster that shares the pixel's
    /// plane texel only where the origin is higher than twice this above the plane through the
    /// pixel's anchor (beam.glsl).
    float plane_stray = 0.0f;
    /// The BVH peer's nodes (BvhNode, four RGBA32UI texels each) in place of cells and sub-grids.
    PackedArray nodes;
    TraceVariant variant;
    /// The arrays the walk reads, in their texture units' order: cells, subgrids, ref_tris, tris
    /// for a grid; nodes, ref_tris, tris for a BVH.
    [[nodiscard]] std::vector<const PackedArray*> arrays() const;
    /// #define lines for the shaders: layouts and shared constants. The walk's variant defines
    /// come from decide_walk() (walk_variant.hpp), which reads `variant`.
    std::string defines;
    [[nodiscard]] int64_t bytes() const;
    [[nodiscard]] int pages() const;
};

/// The shader files of a fragment program that traces shadow rays through a packed scene, in
/// the order they are concatenated, ending with `main` (the stage that calls trace_shadow_ray):
/// the grid's walk, or with `bvh` the BVH peer's.
[[nodiscard]] std::vector<std::string> trace_shader_files(const std::string& main, bool bvh = false);

/// TraceVariant::skip_empty_coarse for grid `g`: always without sub-grids, with them where at
/// least kSkipEmptyCoarseFraction of the coarse cells are empty.
[[nodiscard]] bool wants_skip_empty_coarse(const TwoLevelGrid& g);

/// Packs `gs` for textures within `limits`: its BVH where it has one (BuildSettings::bvh), else
/// its grid. Throws InputError when an array cannot fit.
[[nodiscard]] PackedScene pack_scene(const GridScene& gs, const TextureLimits& limits);

}  // namespace gridshadow
