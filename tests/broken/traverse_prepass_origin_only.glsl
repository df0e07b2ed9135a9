// Broken variant (patch of traverse.glsl, see test::shader_dir_with_patch): the pre-pass keeps
// only the rays that start inside the grid box, the shortcut "a ray from outside cannot need a
// walk". A ray from the ground outside the box that crosses it towards the light is answered
// lit without a walk: holes that the CPU mirror and the exact reference must both find.
//-     return t_enter <= t_box_exit;
    return t_enter == 0.0 && t_enter <= t_box_exit;
