// Broken variant (patch of traverse.glsl, see test::shader_dir_with_patch): the fine walk does
// not stop where the segment leaves the coarse cell and walks on to the sub-grid's edge. Every
// answer is still right (triangles are tested on the whole segment); only the work counters
// can tell, which is what GpuCountersEqualCpuMirror must catch.
//-                     if (!advance(fine, o, dir, inv, stp, jump_radius(list), f_end, f_cell, f_next, f_leave)) {
                    if (!advance(fine, o, dir, inv, stp, jump_radius(list), 3.0e38, f_cell, f_next, f_leave)) {
