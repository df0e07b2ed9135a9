// Broken variant (patch of traverse.glsl, see test::shader_dir_with_patch): the focus box exactly
// its casters' bounds, no margin. The float clip then rounds some segments that touch the teapot's
// extreme vertices out of the box, and the pre-pass answers them without the walk.
//-         precise float lo = GS_FOCUS_LO[a] - GS_GRID_DELTA;
        precise float lo = GS_FOCUS_LO[a] + 2.0 * GS_GRID_DELTA;
//-         precise float hi = GS_FOCUS_HI[a] + GS_GRID_DELTA;
        precise float hi = GS_FOCUS_HI[a] - 2.0 * GS_GRID_DELTA;
