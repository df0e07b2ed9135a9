// mask_resolve.frag: the shadow codes of a mask frame (shade.frag's) as the caller's R8 mask:
// 1 lit or no geometry, 0 shadowed or facing away, 0.5 unfinished (a walk no pass finished).
uniform usampler2D u_code;
out float o_mask;
void main() {
    uint code = texelFetch(u_code, ivec2(gl_FragCoord.xy), 0).x;
    o_mask = code == 0u || code == 255u ? 1.0 : (code == 3u ? 0.5 : 0.0);
}
