// intersect.glsl: watertight ray/triangle test (Woop, Benthin, Wald 2013), mirrored by
// intersect_watertight() in runtime/trace/cpu_traverse.cpp. `precise` keeps the compiler from fusing
// the edge functions into FMAs differently per triangle: a shared edge must give exactly opposite
// values in both triangles, so a ray through it is inside at least one (docs/design.md §2 C3).

struct WatertightRay {
    vec3 origin;
    int kx, ky, kz;
    float sx, sy, sz;
};

WatertightRay make_watertight_ray(vec3 o, vec3 d) {
    vec3 ad = abs(d);
    int kz = ad.x > ad.y ? (ad.x > ad.z ? 0 : 2) : (ad.y > ad.z ? 1 : 2);
    int kx = kz == 2 ? 0 : kz + 1;
    int ky = kx == 2 ? 0 : kx + 1;
    if (d[kz] < 0.0) { int t = kx; kx = ky; ky = t; }
    WatertightRay r;
    r.origin = o;
    r.kx = kx; r.ky = ky; r.kz = kz;
    precise float sx = d[kx] / d[kz];
    precise float sy = d[ky] / d[kz];
    precise float sz = 1.0 / d[kz];
    r.sx = sx; r.sy = sy; r.sz = sz;
    return r;
}

bool intersect_watertight(WatertightRay r, vec3 v0, vec3 v1, vec3 v2, float t_min, float t_max) {
    precise vec3 a = v0 - r.origin;
    precise vec3 b = v1 - r.origin;
    precise vec3 c = v2 - r.origin;
    precise float ax = a[r.kx] - r.sx * a[r.kz];
    precise float ay = a[r.ky] - r.sy * a[r.kz];
    precise float bx = b[r.kx] - r.sx * b[r.kz];
    precise float by = b[r.ky] - r.sy * b[r.kz];
    precise float cx = c[r.kx] - r.sx * c[r.kz];
    precise float cy = c[r.ky] - r.sy * c[r.kz];
    precise float u = cx * by - cy * bx;
    precise float v = ax * cy - ay * cx;
    precise float w = bx * ay - by * ax;
    if ((u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0)) return false;
    precise float det = u + v + w;
    if (det == 0.0) return false;
    precise float az = r.sz * a[r.kz];
    precise float bz = r.sz * b[r.kz];
    precise float cz = r.sz * c[r.kz];
    precise float t = u * az + v * bz + w * cz;
    if (det < 0.0) { t = -t; det = -det; }
    return t > t_min * det && t < t_max * det;
}
