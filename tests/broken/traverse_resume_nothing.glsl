// Broken variant (patch of traverse.glsl, see test::shader_dir_with_patch): the resume pass
// forgets where the walk was cut and starts it afresh, so it is cut at the same place again and
// no round finishes it: the pixels keep code 3 (unfinished), which gridshadow-check must count
// as errors, never as answers (Verification.CutWalksResumedExactly).
//-     g_resume = imageLoad(u_resume_state, px);
    g_resume = uvec4(kFresh);
