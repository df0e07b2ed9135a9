// Broken variant (patch of traverse.glsl, see test::shader_dir_with_patch): the focus box a delta
// smaller than its casters' bounds on every side (a margin forgotten, and one rounding step the
// wrong way). A segment that passes just inside the teapot's extreme vertices is answered by the
// big casters alone and misses the teapot's triangles there.
//-     clip_to_widened_box(GS_FOCUS_LO, GS_FOCUS_HI, o, safe_inv3(dir), t_in, t_out);
    clip_to_widened_box(GS_FOCUS_LO + 4.0 * GS_GRID_DELTA, GS_FOCUS_HI - 4.0 * GS_GRID_DELTA, o, safe_inv3(dir), t_in, t_out);
