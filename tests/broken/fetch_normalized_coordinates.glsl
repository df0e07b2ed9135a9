// TEST-ONLY broken variant (never shipped): fetch.glsl with NORMALIZED float texel coordinates
// for the paged (2D array) path. Texels land on the wrong side of a rounding and wrong triangles
// come back: the triangle-shaped holes the check must find.
//
// texture buffer or a 2D texture array whose layers are the pages; gs_texel_coord mirrors the C++
// texel_coord() (runtime/texture_layout.hpp). The GS_* layout defines are generated from C++.
// Never a sampler array indexed per pixel: llvmpipe silently returns wrong texels (DESIGN §8).

ivec3 gs_texel_coord(int i, int xbits, int ybits) {
    return ivec3(i & ((1 << xbits) - 1), (i >> xbits) & ((1 << ybits) - 1), i >> (xbits + ybits));
}

// Normalized coordinates across pages, as a single-texture design would compute them: the
// row index of texel i is addressed in [0, 1) over all pages stacked (height * layers rows), then
// turned back into (y, layer) in float. With a layer count that is not a power of two the
// products round, and near page boundaries the row lands one texel off.
vec3 gs_normalized_coord(int i, int xbits, int ybits, int layers) {
    float w = float(1 << xbits), h = float(1 << ybits);
    float rows = h * float(layers);
    float v = float(i >> xbits) / rows;              // normalized row over all pages, at the texel edge
    float page = floor(v * float(layers));
    float y = (v * float(layers) - page) * h;        // row within the page, in texels
    return vec3((float(i & ((1 << xbits) - 1)) + 0.5) / w, y / h, page);
}

// Cells: RG32UI, one texel per cell (CellRecord: begin, count | GS_SUBGRID_FLAG).
#if GS_CELLS_BUFFER
uniform usamplerBuffer u_cells;
uvec2 fetch_cell(int i) { return texelFetch(u_cells, i).xy; }
#else
uniform usampler2DArray u_cells;
uvec2 fetch_cell(int i) { return texture(u_cells, gs_normalized_coord(i, GS_CELLS_XBITS, GS_CELLS_YBITS, textureSize(u_cells, 0).z)).xy; }
#endif

// Sub-grid headers: RGBA32UI, three texels per sub-grid (SubgridRecord).
#if GS_SUBGRIDS_BUFFER
uniform usamplerBuffer u_subgrids;
uvec4 fetch_subgrid_texel(int i) { return texelFetch(u_subgrids, i); }
#else
uniform usampler2DArray u_subgrids;
uvec4 fetch_subgrid_texel(int i) { return texelFetch(u_subgrids, gs_texel_coord(i, GS_SUBGRIDS_XBITS, GS_SUBGRIDS_YBITS), 0); }
#endif

// Reference records: RGBA32F, three texels per reference, the triangle's id in texel 3r's w.
#if GS_REF_TRIS_BUFFER
uniform samplerBuffer u_ref_tris;
vec4 fetch_ref_texel(int i) { return texelFetch(u_ref_tris, i); }
#else
uniform sampler2DArray u_ref_tris;
vec4 fetch_ref_texel(int i) { return texture(u_ref_tris, gs_normalized_coord(i, GS_REF_TRIS_XBITS, GS_REF_TRIS_YBITS, textureSize(u_ref_tris, 0).z)); }
#endif

// Triangles: RGBA32F, three texels per triangle (vertex k of triangle t at texel 3t + k).
#if GS_TRIS_BUFFER
uniform samplerBuffer u_tris;
vec3 fetch_vertex(int t, int k) { return texelFetch(u_tris, 3 * t + k).xyz; }
#else
uniform sampler2DArray u_tris;
vec3 fetch_vertex(int t, int k) { return texture(u_tris, gs_normalized_coord(3 * t + k, GS_TRIS_XBITS, GS_TRIS_YBITS, textureSize(u_tris, 0).z)).xyz; }
#endif
