// Broken variant (patch of shade.frag, see test::shader_dir_with_patch): the mask pass's point
// from the depth alone is not moved by the depth's error bound (only by the unprojection's
// rounding), so it falls behind its own surface about as often as in front of it: acne that
// ShadowMaskPass.FromDepthAloneHasTheErrorTheCheckerCounts must find.
//-     float q = 4.0 * max(u_depth_quantum, gs_ulp(depth));
    float q = 0.0;
