// Broken variant (patch of traverse.glsl, see test::shader_dir_with_patch): the resume pass takes
// every pixel for finished, so the walks the cap cut keep their code 3 (unfinished). What
// gridshadow-check must count as errors, never as answers (Verification.CutWalksResumedExactly).
//-     return g_resume.x != kFresh;
    return false;
