// Broken variant (patch of gridshadow_include.glsl, see test::shader_dir_with_patch): the visible
// point is where the view ray meets the plane, without the Newton step back onto it. Seen from
// afar, the point is off its plane by ulps of the camera's distance, more than the origin offset
// covers: origins fall behind their own triangle.
//-     precise vec3 q = p - gs_plane_residual(p, n, fetch_anchor(triangle_id).xyz) * n;
    precise vec3 q = p;
