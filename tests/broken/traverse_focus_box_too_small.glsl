// Broken variant (patch of traverse.glsl, see test::shader_dir_with_patch): the focus box a delta
// smaller than its casters' bounds on every side (a margin forgotten, and one rounding step the
// wrong way). A segment that passes just inside the teapot's extreme vertices is answered by the
// big casters alone and misses the teapot's triangles there.
//-         precise float lo = GS_FOCUS_LO[a] - GS_GRID_DELTA;
        precise float lo = GS_FOCUS_LO[a] + 3.0 * GS_GRID_DELTA;
//-         precise float hi = GS_FOCUS_HI[a] + GS_GRID_DELTA;
        precise float hi = GS_FOCUS_HI[a] - 3.0 * GS_GRID_DELTA;
