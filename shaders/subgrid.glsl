// subgrid.glsl: a sub-grid header (SubgridRecord in runtime/format/grid.hpp) decoded from its three
// RGBA32UI texels, fetched through fetch.glsl's fetch_subgrid_texel.

struct Subgrid {
    vec3 origin;
    int cells_begin;
    vec3 cell_size;
    ivec3 res;
    uvec2 shared_list;  // (begin, count): a cell record for the triangles spanning the coarse cell
};

Subgrid fetch_subgrid(int s) {
    uvec4 a = fetch_subgrid_texel(3 * s);
    uvec4 b = fetch_subgrid_texel(3 * s + 1);
    uvec4 c = fetch_subgrid_texel(3 * s + 2);
    Subgrid g;
    g.origin = uintBitsToFloat(a.xyz);
    g.cells_begin = int(a.w);
    g.cell_size = uintBitsToFloat(b.xyz);
    uint mask = (1u << GS_SUBGRID_RES_BITS) - 1u;
    g.res = ivec3(int(b.w & mask), int((b.w >> GS_SUBGRID_RES_BITS) & mask), int(b.w >> (2 * GS_SUBGRID_RES_BITS)));
    g.shared_list = c.xy;
    return g;
}
