// fetch.glsl: integer-addressed access to the packed scene (docs/design.md §5). Each array is
// either one texture buffer or a 2D texture array whose layers are the pages; gs_texel_coord
// mirrors the C++ texel_coord() (runtime/trace/texture_layout.hpp). The GS_* layout defines are generated
// from C++.
// Never a sampler array indexed per pixel: llvmpipe silently returns wrong texels
// (docs/design.md §8).

ivec3 gs_texel_coord(int i, int xbits, int ybits) {
    return ivec3(i & ((1 << xbits) - 1), (i >> xbits) & ((1 << ybits) - 1), i >> (xbits + ybits));
}

#if GS_BVH
// BVH nodes (the BVH peer, bvh_traverse.glsl): RGBA32UI, four texels per node (BvhNode in
// runtime/format/bvh.hpp). The BVH has no cells or sub-grids.
#if GS_NODES_BUFFER
uniform usamplerBuffer gs_nodes;
uvec4 fetch_node_texel(int i) { return texelFetch(gs_nodes, i); }
#else
uniform usampler2DArray gs_nodes;
uvec4 fetch_node_texel(int i) { return texelFetch(gs_nodes, gs_texel_coord(i, GS_NODES_XBITS, GS_NODES_YBITS), 0); }
#endif
#else
// Cells: RG32UI, one texel per cell (CellRecord: begin, count | GS_SUBGRID_FLAG).
#if GS_CELLS_BUFFER
uniform usamplerBuffer gs_cells;
uvec2 fetch_cell(int i) { return texelFetch(gs_cells, i).xy; }
#else
uniform usampler2DArray gs_cells;
uvec2 fetch_cell(int i) { return texelFetch(gs_cells, gs_texel_coord(i, GS_CELLS_XBITS, GS_CELLS_YBITS), 0).xy; }
#endif

// Sub-grid headers: RGBA32UI, three texels per sub-grid (SubgridRecord).
#if GS_SUBGRIDS_BUFFER
uniform usamplerBuffer gs_subgrids;
uvec4 fetch_subgrid_texel(int i) { return texelFetch(gs_subgrids, i); }
#else
uniform usampler2DArray gs_subgrids;
uvec4 fetch_subgrid_texel(int i) { return texelFetch(gs_subgrids, gs_texel_coord(i, GS_SUBGRIDS_XBITS, GS_SUBGRIDS_YBITS), 0); }
#endif
#endif

// Reference records: RGBA32F, three texels per reference (vertex k of the triangle that
// reference r names at texel 3r + k; the triangle's id as int bits in texel 3r's w), grouped per
// leaf cell and shared list, so a cell's triangles are contiguous.
#if GS_REF_TRIS_BUFFER
uniform samplerBuffer gs_ref_tris;
vec4 fetch_ref_texel(int i) { return texelFetch(gs_ref_tris, i); }
#else
uniform sampler2DArray gs_ref_tris;
vec4 fetch_ref_texel(int i) { return texelFetch(gs_ref_tris, gs_texel_coord(i, GS_REF_TRIS_XBITS, GS_REF_TRIS_YBITS), 0); }
#endif

// Triangle planes and anchors: RGBA32F, two texels per triangle by id (triangle_plane() and
// triangle_anchor() in runtime/trace/triangle_plane.hpp): the unit normal and offset, then the
// vertex the plane is measured from and the bound on the stored normal's error.
#if GS_TRIS_BUFFER
uniform samplerBuffer gs_tris;
vec4 fetch_plane(int t) { return texelFetch(gs_tris, 2 * t); }
vec4 fetch_anchor(int t) { return texelFetch(gs_tris, 2 * t + 1); }
#else
uniform sampler2DArray gs_tris;
vec4 fetch_plane(int t) { return texelFetch(gs_tris, gs_texel_coord(2 * t, GS_TRIS_XBITS, GS_TRIS_YBITS), 0); }
vec4 fetch_anchor(int t) { return texelFetch(gs_tris, gs_texel_coord(2 * t + 1, GS_TRIS_XBITS, GS_TRIS_YBITS), 0); }
#endif
