// gridshadow_include.glsl: what a caller's own shader uses, after the walk's files (GpuGrid::glsl()
// in include/gridshadow/gpu_grid.hpp puts them together: defines, samplers, uniforms, the walk,
// this). shade.frag, the tools' tracing pass, builds its shadow rays with the same functions, so
// the include answers as gridshadow-render does (docs/api.md, "Exactness").

uniform float gs_offset_floor;  // how far a rounded plane texel strays from its triangle (offset.glsl)

/// The plane of triangle `triangle_id` as the grid stores it: unit normal in xyz, n . x = w.
vec4 gs_triangle_plane(int triangle_id) { return fetch_plane(triangle_id); }

/// Where the view ray eye + s * view_dir meets the plane of triangle `triangle_id`: the point the
/// tools' tracing pass shades for a pixel whose view ray that is (view_dir need not be unit).
vec3 gs_view_ray_point(vec3 eye, vec3 view_dir, int triangle_id) {
    vec4 plane = fetch_plane(triangle_id);
    precise vec3 p = eye + ((plane.w - dot(plane.xyz, eye)) / dot(view_dir, plane.xyz)) * view_dir;
    return p;
}

/// p moved onto `plane` along its normal (one Newton step): a point near the plane (a view-ray
/// point, an interpolated position) ends within a few ulps of its own coordinates of it, the
/// error the ray origin's offset covers (offset.glsl).
vec3 gs_project_to_plane(vec3 p, vec4 plane) {
    precise vec3 q = p - (dot(plane.xyz, p) - plane.w) * plane.xyz;
    return q;
}

/// A shadow ray: origin + t * dir for t in (0, t_max), and the cosine between the shaded side's
/// normal and the direction to the light (<= 0: the side faces away, shadowed by rule).
struct GsShadowRay {
    vec3 origin;
    vec3 dir;
    float t_max;
    float cos_theta;
};

/// The shadow ray of point q on `plane` (gs_project_to_plane), shaded on the side `side` points
/// to, towards a point light at `light` or, with `directional`, in direction `light`.
GsShadowRay gs_shadow_ray(vec3 q, vec4 plane, vec3 side, vec3 light, bool directional) {
    vec3 n = dot(plane.xyz, side) < 0.0 ? -plane.xyz : plane.xyz;
    GsShadowRay r;
    r.cos_theta = dot(n, normalize(directional ? light : light - q));
    r.origin = offset_ray_origin(q, n, plane.w, gs_offset_floor);
    r.dir = directional ? light : light - r.origin;
    r.t_max = directional ? 3.0e38 : 1.0;
    return r;
}

/// 1 where a caster other than triangle `exclude_id` meets origin + t * dir for some t in
/// (0, t_max), 0 where none does, -1 where the driver's loop cap ended the walk before it knew
/// (llvmpipe: 65,535 iterations; only where GpuGrid::may_cut_walks()). A point light at L is
/// dir = L - origin, t_max = 1; a directional light is dir = towards the light, t_max = 3.0e38.
/// exclude_id -1 excludes nothing.
int gs_occlusion(vec3 origin, vec3 dir, float t_max, int exclude_id) {
    bool blocked;
    if (!shadow_ray_needs_walk(origin, dir, t_max, exclude_id, blocked)) return blocked ? 1 : 0;
#if GS_RESUMABLE
    g_cut = false;
#endif
    if (trace_shadow_ray(origin, dir, t_max, exclude_id)) return 1;
#if GS_RESUMABLE
    if (g_cut) return -1;
#endif
    return 0;
}

/// gs_occlusion(...) != 0: a walk the loop cap cut counts as occluded (a shadow, never a hole).
bool gs_occluded(vec3 origin, vec3 dir, float t_max, int exclude_id) {
    return gs_occlusion(origin, dir, t_max, exclude_id) != 0;
}

/// 1.0 where the light reaches point p of triangle `triangle_id` (its id in the grid: the
/// caller's gl_PrimitiveID plus the draw's first triangle), 0.0 where it is shadowed, including
/// by the facing rule (the side of the triangle that `geometric_normal` points to faces away
/// from the light). p need only be near the triangle's plane (an interpolated position, or
/// gs_view_ray_point for answers bit for bit as the tools'). `light` is the light's position,
/// or with `directional` the direction towards it. 0.5 where the loop cap cut the walk
/// (gs_occlusion -1).
float gs_shadow(vec3 p, vec3 geometric_normal, int triangle_id, vec3 light, bool directional) {
    vec4 plane = fetch_plane(triangle_id);
    GsShadowRay r = gs_shadow_ray(gs_project_to_plane(p, plane), plane, geometric_normal, light, directional);
    if (r.cos_theta <= 0.0) return 0.0;
    int o = gs_occlusion(r.origin, r.dir, r.t_max, triangle_id);
    return o == 0 ? 1.0 : (o > 0 ? 0.0 : 0.5);
}
