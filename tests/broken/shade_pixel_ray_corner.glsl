// Broken variant (patch of shade.frag, see test::shader_dir_with_patch): the view ray goes
// through the pixel's corner instead of its centre (window coordinates taken as integers), a
// half-pixel slip that puts visible points next to where the G-buffer saw their triangle.
//-     precise vec3 d = u_ray_corner + gl_FragCoord.x * u_ray_dx + gl_FragCoord.y * u_ray_dy;
    precise vec3 d = u_ray_corner + floor(gl_FragCoord.x) * u_ray_dx + floor(gl_FragCoord.y) * u_ray_dy;
