// Broken variant (patch of gridshadow_include.glsl, see test::shader_dir_with_patch): the visible
// point is where the view ray meets the plane, without the Newton step back onto it. Seen from
// afar, the point is off its plane by ulps of the camera's distance, more than the origin offset
// covers: origins fall behind their own triangle.
//-     precise vec3 q = p - (dot(plane.xyz, p) - plane.w) * plane.xyz;
    precise vec3 q = p;
