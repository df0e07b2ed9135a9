// Arithmetic model (patch of intersect.glsl, traverse.glsl and gridshadow_include.glsl; "//@ FILE"
// picks the file, test::shader_dir_with_patches fills in @ULPS@ and @MODE@): every division and
// reciprocal of the walk, the watertight test and the visible point moved by @ULPS@ float ulps — up
// (mode 0), down (1), or scattered by a hash of its operands and site (2) — as a driver whose
// division is not correctly rounded gives them. The CPU mirror's model is
// runtime/trace/division_error.hpp.
//@ intersect.glsl
//- // intersect.glsl: watertight ray/triangle test (Woop, Benthin, Wald 2013), mirrored by
float gs_inexact(float a, float b, uint site) {
    precise float q = a / b;
    if (isinf(q) || isnan(q) || q == 0.0) return q;
    int n = @ULPS@;
    if (@MODE@ == 1) n = -n;
    if (@MODE@ == 2) {
        uint h = floatBitsToUint(a) * 0x9e3779b9u ^ floatBitsToUint(b) * 0x85ebca6bu ^ site * 0xc2b2ae35u;
        h ^= h >> 16;
        h *= 0x7feb352du;
        h ^= h >> 15;
        n = int(h % uint(2 * @ULPS@ + 1)) - @ULPS@;
    }
    return intBitsToFloat(floatBitsToInt(q) + (q > 0.0 ? n : -n));
}
// intersect.glsl: watertight ray/triangle test (Woop, Benthin, Wald 2013), mirrored by
//-     precise float sx = d[kx] / d[kz];
    precise float sx = gs_inexact(d[kx], d[kz], 9u);
//-     precise float sy = d[ky] / d[kz];
    precise float sy = gs_inexact(d[ky], d[kz], 10u);
//-     precise float sz = 1.0 / d[kz];
    precise float sz = gs_inexact(1.0, d[kz], 11u);
//@ traverse.glsl
//- float safe_inv(float d) { return 1.0 / (abs(d) > 1e-30 ? d : (d < 0.0 ? -1e-30 : 1e-30)); }
float safe_inv(float d) { return gs_inexact(1.0, abs(d) > 1e-30 ? d : (d < 0.0 ? -1e-30 : 1e-30), 0u); }
//-     return Level(origin, cell_size, res, vec3(1.0) / cell_size);
    return Level(origin, cell_size, res, vec3(gs_inexact(1.0, cell_size.x, 6u), gs_inexact(1.0, cell_size.y, 7u),
                                              gs_inexact(1.0, cell_size.z, 8u)));
//-     precise float rel = (p - origin) / size;
    precise float rel = gs_inexact(p - origin, size, 3u);
//@ gridshadow_include.glsl
//-     precise vec3 p = eye + ((plane.w - dot(plane.xyz, eye)) / dot(view_dir, plane.xyz)) * view_dir;
    precise vec3 p = eye + gs_inexact(plane.w - dot(plane.xyz, eye), dot(view_dir, plane.xyz), 20u) * view_dir;
