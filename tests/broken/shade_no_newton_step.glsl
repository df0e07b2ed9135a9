// Broken variant (patch of shade.frag, see test::shader_dir_with_patch): the visible point is
// where the view ray meets the plane, without the Newton step back onto it. Seen from afar, the
// point is off its plane by ulps of the camera's distance, more than the origin offset covers:
// origins fall behind their own triangle.
//-     precise vec3 p = p_ray - (dot(n, p_ray) - plane.w) * n;
    precise vec3 p = p_ray;
