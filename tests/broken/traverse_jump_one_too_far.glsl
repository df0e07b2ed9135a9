// Broken variant (patch of traverse.glsl, see test::shader_dir_with_patch): a jump through empty
// space lands one cell beyond the cube the cell's reach guarantees empty, so it can pass over a
// cell with triangles. EmptySpaceJumpsMatchTheCpuMirror must see answers differ.
//-     ivec3 far_cell = clamp(cell + stp * r, ivec3(0), l.res - 1);
    ivec3 far_cell = clamp(cell + stp * (r > 0 ? r + 1 : 0), ivec3(0), l.res - 1);
