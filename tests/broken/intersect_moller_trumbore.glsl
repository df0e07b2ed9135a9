// TEST-ONLY broken variant (never shipped): Moller-Trumbore with strict edge tests and no
// `precise`. Each triangle computes its own barycentrics, so a ray through an edge shared by two
// triangles can be outside both: holes the exact check must find.
struct WatertightRay {
    vec3 origin;
    vec3 dir;
};

WatertightRay make_watertight_ray(vec3 o, vec3 d) {
    WatertightRay r;
    r.origin = o;
    r.dir = d;
    return r;
}

bool intersect_watertight(WatertightRay r, vec3 v0, vec3 v1, vec3 v2, float t_min, float t_max) {
    vec3 e1 = v1 - v0;
    vec3 e2 = v2 - v0;
    vec3 pv = cross(r.dir, e2);
    float det = dot(e1, pv);
    if (abs(det) < 1e-20) return false;
    float inv = 1.0 / det;
    vec3 tv = r.origin - v0;
    float u = dot(tv, pv) * inv;
    if (u <= 0.0 || u >= 1.0) return false;
    vec3 qv = cross(tv, e1);
    float v = dot(r.dir, qv) * inv;
    if (v <= 0.0 || u + v >= 1.0) return false;
    float t = dot(e2, qv) * inv;
    return t > t_min && t < t_max;
}
