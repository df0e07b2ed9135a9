// Broken variant (patch of traverse.glsl, see test::shader_dir_with_patch): the focus box exactly
// its casters' bounds, no margin. The float clip then rounds some segments that touch the teapot's
// extreme vertices out of the box, and the pre-pass answers them without the walk.
//-     clip_to_widened_box(GS_FOCUS_LO, GS_FOCUS_HI, o, safe_inv3(dir), t_in, t_out);
    clip_to_widened_box(GS_FOCUS_LO + 3.0 * GS_GRID_DELTA, GS_FOCUS_HI - 3.0 * GS_GRID_DELTA, o, safe_inv3(dir), t_in, t_out);
