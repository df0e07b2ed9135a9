// Broken variant (patch of beam.glsl, see test::shader_dir_with_patch): the cone narrowed by one
// kBeamDelta instead of widened, bounding spheres and boxes shrunk by it, a triangle said to
// cover the cone with one delta less to spare. CatchesABeamTestOneDeltaSmall must find beam
// answers the light's rim refutes.
//-     rho += kBeamDelta * (rho + length(v));
    rho -= kBeamDelta * (rho + length(v));
//-     float rho = hr + kBeamDelta * (hr + length(v));
    float rho = hr - kBeamDelta * (hr + length(v));
//-         if (!(dot(m, b.a) > (b.sin_t + kBeamDelta) * lm)) return false;
        if (!(dot(m, b.a) > (b.sin_t - kBeamDelta) * lm)) return false;
//-     b.sin_t = min(sin_t * (1.0 + kBeamDelta), 1.0);
    b.sin_t = min(sin_t * (1.0 - kBeamDelta), 1.0);
