// resume_mark.frag (after version.glsl and the generated defines): keeps the pixels whose walk a
// loop cap cut (their resume state is not GS_RESUME_FRESH) and discards the others, so the
// stencil marks exactly the pixels the next resume pass continues and an occlusion query counts
// them (resume_passes.cpp). Writes no colour (the pass masks colour writes).
uniform usampler2D u_resume_in;

void main() {
    if (texelFetch(u_resume_in, ivec2(gl_FragCoord.xy), 0).x == GS_RESUME_FRESH) discard;
}
