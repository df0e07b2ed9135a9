// Broken variant (patch of traverse.glsl, see test::shader_dir_with_patch): the pre-pass answers
// every ray that misses the focus box as unblocked, the shortcut "outside the focus box there is
// nothing but ground". A ray under the roof of tests/scenes/roof_stadium.json is then lit
// without a walk: answers the CPU mirror must find wrong.
//-             blocked = true;
            blocked = false;
