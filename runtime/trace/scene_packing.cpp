#include "scene_packing.hpp"

#include "bvh_traverse.hpp"
#include "cpu_traverse.hpp"
#include "error.hpp"
#include "focus_box.hpp"
#include "list_clusters.hpp"
#include "loop_cap.hpp"
#include "segment_box.hpp"
#include "surface_point.hpp"
#include "triangle_plane.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>

#include <fmt/format.h>

namespace gridshadow {
namespace {

PackedArray make_array(std::string name, TexelFormat format, std::vector<uint32_t> words,
                       const TextureLimits& limits) {
    PackedArray a;
    a.name = std::move(name);
    a.format = format;
    const int comps = texel_components(format);
    a.layout = choose_texture_layout(static_cast<int64_t>(words.size() / comps), limits, a.name);
    int64_t capacity = a.layout.texels;
    if (a.layout.storage == TextureStorage::array2d)
        capacity = int64_t{a.layout.width()} * a.layout.height() * a.layout.layers;
    words.resize(static_cast<std::size_t>(capacity * comps), 0u);
    a.words = std::move(words);
    return a;
}

uint32_t bits(float f) { return std::bit_cast<uint32_t>(f); }

// Three RGBA32F texels: vertex k in texel k, and in their w the integers w0, w1, w2.
void append_triangle(std::vector<uint32_t>& w, const Triangle& t, uint32_t w0, uint32_t w1 = 0, uint32_t w2 = 0) {
    w.insert(w.end(), {bits(t[0].x), bits(t[0].y), bits(t[0].z), w0, bits(t[1].x), bits(t[1].y),
                       bits(t[1].z), w1, bits(t[2].x), bits(t[2].y), bits(t[2].z), w2});
}

// The most a triangle strays from its plane texel, over the triangles whose texel another triangle
// shares: the only ones a pixel's coplanar shortcut (beam.glsl) can meet, so a scene whose
// tilted triangles each have a texel of their own keeps the shortcut wherever its origins rise.
float shared_texel_stray(std::vector<std::pair<std::array<uint32_t, 4>, float>> texels) {
    std::sort(texels.begin(), texels.end());
    float worst = 0.0f;
    for (std::size_t i = 0; i < texels.size();) {
        std::size_t j = i + 1;
        float stray = texels[i].second;
        for (; j < texels.size() && texels[j].first == texels[i].first; ++j) stray = std::max(stray, texels[j].second);
        if (j - i > 1) worst = std::max(worst, stray);
        i = j;
    }
    return worst;
}

}  // namespace

int texel_components(TexelFormat f) {
    switch (f) {
        case TexelFormat::r32ui: return 1;
        case TexelFormat::rg32ui: return 2;
        case TexelFormat::rgba32ui:
        case TexelFormat::rgba32f: return 4;
    }
    return 1;
}

std::vector<const PackedArray*> PackedScene::arrays() const {
    if (variant.bvh) return {&nodes, &ref_tris, &tris};
    return {&cells, &subgrids, &ref_tris, &tris};
}

int64_t PackedScene::bytes() const {
    int64_t b = 0;
    for (const PackedArray* a : arrays()) b += static_cast<int64_t>(a->words.size()) * 4;
    return b;
}

int PackedScene::pages() const {
    int n = 0;
    for (const PackedArray* a : arrays()) n += a->layout.pages();
    return n;
}

std::vector<std::string> trace_shader_files(const std::string& main, bool bvh) {
    if (bvh)
        return {"version.glsl", "fetch.glsl", "intersect.glsl", "box.glsl", "offset.glsl", "walk_counters.glsl",
                "bvh_traverse.glsl", "light_samples.glsl", "beam.glsl", "gridshadow_include.glsl", main};
    return {"version.glsl", "fetch.glsl", "subgrid.glsl", "intersect.glsl", "box.glsl", "offset.glsl", "walk_counters.glsl",
            "traverse.glsl", "light_samples.glsl", "beam.glsl", "gridshadow_include.glsl", main};
}

bool wants_skip_empty_coarse(const TwoLevelGrid& g) {
    // The extra loop runs at least once per coarse step (llvmpipe), so with sub-grids it pays
    // only where rays cross runs of empty coarse cells: it gains where most coarse cells are
    // empty and loses a little where few are (measured: docs/performance.md).
    if (g.subgrids.empty()) return true;
    std::size_t empty_coarse = 0;
    for (std::size_t i = 0; i < g.coarse_cell_count(); ++i) empty_coarse += g.cells[i].count == 0;
    return static_cast<double>(empty_coarse) >= kSkipEmptyCoarseFraction * static_cast<double>(g.coarse_cell_count());
}

PackedScene pack_scene(const GridScene& gs, const TextureLimits& limits) {
    const TwoLevelGrid& g = gs.grid;
    const bool bvh = !gs.bvh.empty();
    PackedScene p;
    p.variant.bvh = bvh;
    std::vector<uint32_t> w;
    if (bvh) {
        // BvhNode is the texel layout itself (bvh.hpp): copied word for word.
        if (gs.bvh.width() == 4) {
            w.resize(gs.bvh.wide.size() * (sizeof(BvhNode4) / 4));
            std::memcpy(w.data(), gs.bvh.wide.data(), w.size() * 4);
        } else {
            w.resize(gs.bvh.nodes.size() * (sizeof(BvhNode) / 4));
            std::memcpy(w.data(), gs.bvh.nodes.data(), w.size() * 4);
        }
        p.nodes = make_array("NODES", TexelFormat::rgba32ui, std::move(w), limits);
        w.clear();
    }
    w.reserve(g.cells.size() * 2);
    for (std::size_t i = 0; i < g.cells.size() && !bvh; ++i) {
        const CellRecord& c = g.cells[i];
        // An empty cell's reference range is never read: it carries the cell's reach instead
        // (traverse.glsl's jump_radius), 0 where the grid has none.
        const bool has_reach = c.count == 0 && i < g.empty_reach.size();
        w.push_back(c.count != 0 ? c.begin : has_reach ? g.empty_reach[i] : 0u);
        w.push_back(c.count);
    }
    p.cells = make_array("CELLS", TexelFormat::rg32ui, std::move(w), limits);
    w.clear();
    for (const SubgridRecord& s : bvh ? std::vector<SubgridRecord>{} : g.subgrids) {
        w.insert(w.end(), {bits(s.origin.x), bits(s.origin.y), bits(s.origin.z), s.cells_begin,
                           bits(s.cell_size.x), bits(s.cell_size.y), bits(s.cell_size.z),
                           s.resolution_packed, s.shared_begin, s.shared_count, s.unused[0],
                           s.unused[1]});
    }
    p.subgrids = make_array("SUBGRIDS", TexelFormat::rgba32ui, std::move(w), limits);
    // The shader addresses reference texel 3 r + k with 32-bit signed integers; triangle ids
    // (R32I in the G-buffer, int bits in those texels) are held to the same bound.
    constexpr std::size_t kMaxRecords = 0x7FFFFFFF / 3;
    const std::vector<uint32_t>& references = bvh ? gs.bvh.references : g.references;
    if (references.size() > kMaxRecords || gs.scene.triangles.size() > kMaxRecords || std::max(gs.bvh.nodes.size(), 2 * gs.bvh.wide.size()) > kMaxRecords / 2)
        throw InputError(fmt::format("{} references and {} triangles: more than the shader can address "
                                     "(at most {} each); use a larger budget",
                                     references.size(), gs.scene.triangles.size(), kMaxRecords));
    w.clear();
    w.reserve(references.size() * 12);
    // The id rides in the first texel's w as integer bits (RGBA32F round-trips every bit
    // pattern, docs/design.md §8). Where a cluster starts (list_clusters.hpp), the second
    // texel's w is the texel of its box and the third's its size; the boxes follow the
    // references, two texels each (lo, hi).
    const bool clusters = !bvh && !g.cluster.empty();
    std::vector<uint32_t> boxes;
    const uint64_t boxes_begin = 3 * static_cast<uint64_t>(references.size());
    std::size_t next_cluster = 0;  // g.clusters is in the order of the references
    for (std::size_t r = 0; r < references.size(); ++r) {
        const uint32_t id = references[r];
        const uint32_t n = clusters ? g.cluster[r] : 0u;
        if (n == 0) {
            append_triangle(w, gs.scene.triangles[id], id);
            continue;
        }
        const Bounds b = g.clusters.at(next_cluster++).box;
        const uint64_t box = boxes_begin + boxes.size() / 4;
        if (box > 0x7FFFFFFF)
            throw InputError(fmt::format("{} references and their cluster boxes: more than the shader can address; use a "
                                         "larger budget", references.size()));
        append_triangle(w, gs.scene.triangles[id], id, static_cast<uint32_t>(box), n);
        boxes.insert(boxes.end(), {bits(b.lo.x), bits(b.lo.y), bits(b.lo.z), 0u, bits(b.hi.x), bits(b.hi.y), bits(b.hi.z), 0u});
    }
    w.insert(w.end(), boxes.begin(), boxes.end());
    p.ref_tris = make_array("REF_TRIS", TexelFormat::rgba32f, std::move(w), limits);
    w.clear();
    w.reserve(gs.scene.triangles.size() * 8);
    // (plane texel, stray) of every triangle, for the strays of texels more than one triangle has.
    std::vector<std::pair<std::array<uint32_t, 4>, float>> texels;
    texels.reserve(gs.scene.triangles.size());
    for (const Triangle& t : gs.scene.triangles) {
        const glm::vec4 plane = triangle_plane(t), anchor = triangle_anchor(t);
        texels.push_back({{bits(plane.x), bits(plane.y), bits(plane.z), bits(plane.w)}, plane_stray(t, plane)});
        w.insert(w.end(), {bits(plane.x), bits(plane.y), bits(plane.z), bits(plane.w), bits(anchor.x), bits(anchor.y),
                           bits(anchor.z), bits(anchor.w)});
    }
    p.tris = make_array("TRIS", TexelFormat::rgba32f, std::move(w), limits);
    p.plane_stray = shared_texel_stray(std::move(texels));

    // The BVH's walk has none of the grid's variants: no resume passes (a walk the loop cap ends
    // answers "blocked", bvh_traverse.glsl) and no focus box.
    p.variant.single_cell = !bvh && g.cells.size() == 1 && g.subgrids.empty();
    p.variant.jump_empty = !bvh && !g.empty_reach.empty() && !p.variant.single_cell;
    p.variant.has_fine = !bvh && !g.subgrids.empty();
    p.variant.skip_empty_coarse = !bvh && wants_skip_empty_coarse(g);
    // The bound walks every cell: only where the driver caps loops at all.
    p.variant.resume_passes = limits.loop_cap > 0 && !bvh ? resume_passes_needed(walk_loop_bound(g), limits.loop_cap) : 0;
    p.variant.loop_cap = limits.loop_cap;
    const std::optional<FocusBox> focus = bvh ? std::nullopt : find_focus_box(gs);
    p.variant.focus_big = focus ? static_cast<int>(focus->big.size()) : 0;
    std::size_t ground_begin = gs.scene.triangles.size();
    while (ground_begin > 0 && !gs.scene.caster[ground_begin - 1]) --ground_begin;
    for (const PackedArray* a : p.arrays()) p.defines += glsl_layout_defines(a->name, a->layout);
    p.defines += fmt::format("#define GS_BVH {}\n#define GS_CLUSTERS {}\n", bvh ? 1 : 0, clusters ? 1 : 0);
    p.defines += glsl_box_defines();
    if (bvh) p.defines += glsl_bvh_defines(gs.bvh);
    p.defines += fmt::format("#define GS_SUBGRID_FLAG {}u\n#define GS_SUBGRID_RES_BITS {}\n",
                             kSubgridFlag, kSubgridResBits);
    // The variant's defines come from decide_walk() (walk_variant.hpp), not from here.
    p.defines += fmt::format("#define GS_RESUME_FRESH {}u\n", kResumeFresh);
    p.defines += fmt::format("#define GS_GROUND_BEGIN {}\n", ground_begin);
    p.defines += fmt::format("#define GS_DEFAULT_ALBEDO vec3({:.9g}, {:.9g}, {:.9g})\n#define GS_GROUND_ALBEDO vec3({:.9g}, {:.9g}, {:.9g})\n",
                             kDefaultAlbedo.r, kDefaultAlbedo.g, kDefaultAlbedo.b, kGroundAlbedo.r, kGroundAlbedo.g,
                             kGroundAlbedo.b);
    // The fine margin as its exact bit pattern (a decimal literal could round differently).
    p.defines += fmt::format("#define GS_GRID_DELTA uintBitsToFloat({}u)\n", bits(g.delta));
    p.defines += focus_defines(focus, gs.scene);
    p.defines += glsl_offset_defines();
    return p;
}

}  // namespace gridshadow
