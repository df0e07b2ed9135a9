// Broken variant (patch of shade.frag, see test::shader_dir_with_patch): no probe of the
// driver's loop cap after an area light's samples, so a walk the cap ended after other walks of
// the same invocation can pass for finished. CatchesALoopCapNoProbeNotices must find wrong pixels
// on llvmpipe (the brute grid's 16 samples reach its cap).
//-             if (beam == kBeamSampled && probe < u_cap_probe) g_cut = true;
            probe = 0;
