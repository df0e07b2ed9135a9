// TEST-ONLY broken variant (never shipped): fetch.glsl with the triangle pages as an ARRAY OF
// SAMPLERS indexed per pixel, the design that split triangles across several textures. On
// llvmpipe a non-uniform index returns wrong texels without an error (DESIGN §8): holes the check
// must find. The test binds one 2D texture per page to u_tri_pages[k].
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

// References: R32UI, global triangle ids grouped per leaf cell.
#if GS_REFS_BUFFER
uniform usamplerBuffer u_refs;
int fetch_ref(int i) { return int(texelFetch(u_refs, i).x); }
#else
uniform usampler2DArray u_refs;
int fetch_ref(int i) { return int(texelFetch(u_refs, gs_texel_coord(i, GS_REFS_XBITS, GS_REFS_YBITS), 0).x); }
#endif

// Triangles: RGBA32F, three texels per triangle (vertex k of triangle t at texel 3t + k).
#if GS_TRIS_BUFFER
uniform samplerBuffer u_tris;
vec3 fetch_vertex(int t, int k) { return texelFetch(u_tris, 3 * t + k).xyz; }
#else
uniform sampler2D u_tri_pages[8];
vec3 fetch_vertex(int t, int k) {
    ivec3 c = gs_texel_coord(3 * t + k, GS_TRIS_XBITS, GS_TRIS_YBITS);
    return texelFetch(u_tri_pages[c.z], c.xy, 0).xyz;
}
#endif
