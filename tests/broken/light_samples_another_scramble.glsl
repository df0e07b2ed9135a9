// Broken variant (patch of light_samples.glsl, see test::shader_dir_with_patch): the last
// constant of the Owen scramble one off, so every pixel takes samples from another sequence than
// the documented one, as well distributed. CatchesSamplesFromAnotherSequence must find the first
// sample of every pixel not regenerated, and wrong samples.
//-     x ^= x * 0x8d22f6e6u;
    x ^= x * 0x8d22f6e7u;
