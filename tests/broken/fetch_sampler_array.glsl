// TEST-ONLY broken variant (never shipped): shaders/fetch.glsl with the walk's triangle pages (the
// reference records) as an ARRAY OF SAMPLERS indexed per pixel, the design that split triangles
// across several textures. On llvmpipe a non-uniform index returns wrong texels without an error
// (docs/design.md §8): holes the check must find. The test binds one 2D texture per page to
// u_ref_pages[k].
//
// A patch, applied by test::shader_dir_with_patch: each "//- " line names a line of fetch.glsl
// exactly, and the lines after it replace that line.
//- uniform sampler2DArray gs_ref_tris;
uniform sampler2D u_ref_pages[16];
//- vec4 fetch_ref_texel(int i) { return texelFetch(gs_ref_tris, gs_texel_coord(i, GS_REF_TRIS_XBITS, GS_REF_TRIS_YBITS), 0); }
vec4 fetch_ref_texel(int i) {
    ivec3 c = gs_texel_coord(i, GS_REF_TRIS_XBITS, GS_REF_TRIS_YBITS);
    return texelFetch(u_ref_pages[c.z], c.xy, 0);
}
