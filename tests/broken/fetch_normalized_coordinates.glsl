// TEST-ONLY broken variant (never shipped): shaders/fetch.glsl with NORMALIZED float texel
// coordinates for the paged (2D array) path. Texels land on the wrong side of a rounding and wrong
// triangles come back: the triangle-shaped holes the check must find.
//
// A patch, applied by test::shader_dir_with_patch: each "//- " line names a line of fetch.glsl
// exactly, and the lines after it replace that line.
//- ivec3 gs_texel_coord(int i, int xbits, int ybits) {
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

ivec3 gs_texel_coord(int i, int xbits, int ybits) {
//- uvec2 fetch_cell(int i) { return texelFetch(gs_cells, gs_texel_coord(i, GS_CELLS_XBITS, GS_CELLS_YBITS), 0).xy; }
uvec2 fetch_cell(int i) { return texture(gs_cells, gs_normalized_coord(i, GS_CELLS_XBITS, GS_CELLS_YBITS, textureSize(gs_cells, 0).z)).xy; }
//- vec4 fetch_ref_texel(int i) { return texelFetch(gs_ref_tris, gs_texel_coord(i, GS_REF_TRIS_XBITS, GS_REF_TRIS_YBITS), 0); }
vec4 fetch_ref_texel(int i) { return texture(gs_ref_tris, gs_normalized_coord(i, GS_REF_TRIS_XBITS, GS_REF_TRIS_YBITS, textureSize(gs_ref_tris, 0).z)); }
//- vec4 fetch_plane(int t) { return texelFetch(gs_tris, gs_texel_coord(2 * t, GS_TRIS_XBITS, GS_TRIS_YBITS), 0); }
vec4 fetch_plane(int t) { return texture(gs_tris, gs_normalized_coord(2 * t, GS_TRIS_XBITS, GS_TRIS_YBITS, textureSize(gs_tris, 0).z)); }
//- vec4 fetch_anchor(int t) { return texelFetch(gs_tris, gs_texel_coord(2 * t + 1, GS_TRIS_XBITS, GS_TRIS_YBITS), 0); }
vec4 fetch_anchor(int t) { return texture(gs_tris, gs_normalized_coord(2 * t + 1, GS_TRIS_XBITS, GS_TRIS_YBITS, textureSize(gs_tris, 0).z)); }
