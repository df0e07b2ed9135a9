// TEST-ONLY broken variant (never shipped): fetch.glsl with the walk's triangle pages (the
// reference records) as an ARRAY OF SAMPLERS indexed per pixel, the design that split triangles
// across several textures. On llvmpipe a non-uniform index returns wrong texels without an error
// (DESIGN §8): holes the check must find. The test binds one 2D texture per page to u_ref_pages[k].
//
// fetch.glsl: integer-addressed access to the packed scene (DESIGN §5). Each array is either one
// texture buffer or a 2D texture array whose layers are the pages; gs_texel_coord mirrors the C++
// texel_coord() (runtime/texture_layout.hpp). The GS_* layout defines are generated from C++.
// Never a sampler array indexed per pixel: llvmpipe silently returns wrong texels (DESIGN §8).

ivec3 gs_texel_coord(int i, int xbits, int ybits) {
    return ivec3(i & ((1 << xbits) - 1), (i >> xbits) & ((1 << ybits) - 1), i >> (xbits + ybits));
}

// Cells: RG32UI, one texel per cell (CellRecord: begin, count | GS_SUBGRID_FLAG).
#if GS_CELLS_BUFFER
uniform usamplerBuffer u_cells;
uvec2 fetch_cell(int i) { return texelFetch(u_cells, i).xy; }
#else
uniform usampler2DArray u_cells;
uvec2 fetch_cell(int i) { return texelFetch(u_cells, gs_texel_coord(i, GS_CELLS_XBITS, GS_CELLS_YBITS), 0).xy; }
#endif

// Sub-grid headers: RGBA32UI, three texels per sub-grid (SubgridRecord).
#if GS_SUBGRIDS_BUFFER
uniform usamplerBuffer u_subgrids;
uvec4 fetch_subgrid_texel(int i) { return texelFetch(u_subgrids, i); }
#else
uniform usampler2DArray u_subgrids;
uvec4 fetch_subgrid_texel(int i) { return texelFetch(u_subgrids, gs_texel_coord(i, GS_SUBGRIDS_XBITS, GS_SUBGRIDS_YBITS), 0); }
#endif

// Reference records (the walk's triangle data) as an ARRAY OF SAMPLERS, one 2D texture per page,
// indexed by the page each texel is on: a non-uniform index.
#if GS_REF_TRIS_BUFFER
uniform samplerBuffer u_ref_tris;
vec4 fetch_ref_texel(int i) { return texelFetch(u_ref_tris, i); }
#else
uniform sampler2D u_ref_pages[8];
vec4 fetch_ref_texel(int i) {
    ivec3 c = gs_texel_coord(i, GS_REF_TRIS_XBITS, GS_REF_TRIS_YBITS);
    return texelFetch(u_ref_pages[c.z], c.xy, 0);
}
#endif

// Triangles: RGBA32F, three texels per triangle, by id (the visible triangle's normal).
#if GS_TRIS_BUFFER
uniform samplerBuffer u_tris;
vec3 fetch_vertex(int t, int k) { return texelFetch(u_tris, 3 * t + k).xyz; }
#else
uniform sampler2DArray u_tris;
vec3 fetch_vertex(int t, int k) { return texelFetch(u_tris, gs_texel_coord(3 * t + k, GS_TRIS_XBITS, GS_TRIS_YBITS), 0).xyz; }
#endif
