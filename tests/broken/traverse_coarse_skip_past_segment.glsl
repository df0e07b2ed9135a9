// Broken variant (patch of traverse.glsl, see test::shader_dir_with_patch): the coarse loop over
// empty cells does not stop where the segment ends and walks on to the grid's edge. Every answer
// is still right (triangles are tested on the whole segment); only the work counters can tell,
// which is what GpuCountersEqualCpuMirror must catch on a grid that uses the loop.
//-             if (!advance(coarse, o, dir, inv, stp, jump_radius(c), t_end, cell, t_next, t_leave)) return false;
            if (!advance(coarse, o, dir, inv, stp, jump_radius(c), 3.0e38, cell, t_next, t_leave)) return false;
