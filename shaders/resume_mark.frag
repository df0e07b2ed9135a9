// resume_mark.frag (after version.glsl and the generated defines): keeps the pixels whose walk a
// loop cap cut (shadow code 3, GS_CODE_UNFINISHED, in u_code_in, the attachment the tracing
// passes write their answers to) and discards the others, so the stencil marks exactly the
// pixels the next resume pass continues and an occlusion query counts them (resume_passes.cpp).
// Writes no colour (the pass masks colour writes).
uniform usampler2D u_code_in;

void main() {
    if (texelFetch(u_code_in, ivec2(gl_FragCoord.xy), 0).x != GS_CODE_UNFINISHED) discard;
}
