// offset.glsl: the visible point moved onto its triangle's plane, and the shadow ray's origin
// moved off it (docs/design.md §2 C4). The residual of a point p is n . (p - a), measured from
// the triangle's anchor vertex a with the stored normal n and computed without rounding error of
// its own (TwoSum and Dekker's product: GLSL rounds + - * correctly, and `precise` keeps every
// step as written), so the projected point q is off the exact plane by its coordinates' rounding
// (0.87 ulp) plus the stored normal's tilt, nu |q - a|. The origin adds GS_OFFSET_ULPS ulps of
// the magnitude M and that tilt along the visible side's normal: strictly on the visible side, at
// most 3.74 ulp(M) + 2 tilt above the exact plane. Never a fixed absolute epsilon, never the
// scene's extent. Mirrored by runtime/trace/surface_point.cpp.

// The float spacing at m >= 0: the power of two of its exponent times 2^-23 (0 for 0 and denormals).
float gs_ulp(float m) { return intBitsToFloat(floatBitsToInt(m) & 0x7f800000) * (1.0 / 8388608.0); }

// n . (p - a): p - a as a float and its error (TwoSum), each product n_i d_i as a float and its
// error (Dekker, Veltkamp's split by 4097 = 2^12 + 1), the sum compensated.
float gs_plane_residual(vec3 p, vec3 n, vec3 a) {
    precise vec3 d = p - a;
    precise vec3 bb = d - p;
    precise vec3 dl = (p - (d - bb)) + (-a - bb);
    precise vec3 cn = 4097.0 * n;
    precise vec3 nh = cn - (cn - n);
    precise vec3 nl = n - nh;
    precise vec3 cd = 4097.0 * d;
    precise vec3 dh = cd - (cd - d);
    precise vec3 dlo = d - dh;
    precise vec3 ph = n * d;
    precise vec3 pl = ((nh * dh - ph) + nh * dlo + nl * dh) + nl * dlo;
    precise float s1 = ph.x + ph.y;
    precise float z1 = s1 - ph.x;
    precise float e1 = (ph.x - (s1 - z1)) + (ph.y - z1);
    precise float s2 = s1 + ph.z;
    precise float z2 = s2 - s1;
    precise float e2 = (s1 - (s2 - z2)) + (ph.z - z2);
    precise float err = (e1 + e2) + ((pl.x + pl.y + pl.z) + ((n.x * dl.x + n.y * dl.y) + n.z * dl.z));
    precise float r = s2 + err;
    return r;
}

// nu |q - a| for the anchor (a, nu), rounded up generously (the length's own error).
float gs_plane_tilt(vec3 q, vec4 anchor) {
    precise vec3 d = q - anchor.xyz;
    precise float len = sqrt((d.x * d.x + d.y * d.y) + d.z * d.z);
    precise float t = anchor.w * len * (1.0 + 1.0 / 262144.0);
    return t;
}

vec3 offset_ray_origin(vec3 q, vec3 n, float tilt) {
    precise float m = (max(max(abs(q.x), abs(q.y)), abs(q.z)) + tilt) * (1.0 + 1.0 / 1048576.0);
    precise float s = GS_OFFSET_ULPS * gs_ulp(m) + tilt;
    precise vec3 o = q + s * n;
    return o;
}
