#pragma once
// The pre-pass (docs/design.md §3 "skip what the scene does not need", measured in
// docs/performance.md): a cheap full-screen pass answers the pixels or segments that need no walk
// and clears their stencil, so the tracing pass runs only on the rest. llvmpipe skips a group of 8
// pixels whose early stencil test fails before shading it; no branch inside the tracing shader can
// (it runs every branch, masked). The pre-pass itself costs about a plain full-screen pass and
// more, so it runs only where rays can miss the grid box.

#include <gridshadow/render_settings.hpp>  // Prepass

#include "grid.hpp"

namespace gridshadow {

class Framebuffer;
class ShaderProgram;

/// Whether `p` asks for the pre-pass on `gs`; `single_cell`: the packed variant has no walk;
/// `focus`: the pre-pass answers rays that miss a focus box too.
[[nodiscard]] inline bool use_prepass(Prepass p, const GridScene& gs, bool single_cell, bool focus) {
    if (p != Prepass::automatic) return p == Prepass::always;
    return !single_cell && (focus || geometry_beyond_grid(gs));
}

/// Draws `prepass` over the whole of `target` (bound, with a stencil buffer; a VAO for the
/// full-screen triangle bound): every fragment it keeps answers its pixel and clears the pixel's
/// stencil, every one it discards leaves stencil 1. Returns with the stencil test on, passing
/// only stencil-1 pixels, so the next draw (the tracing pass) covers just those; call
/// end_prepass() after it.
void draw_prepass(const Framebuffer& target, const ShaderProgram& prepass);
/// After draw_prepass: draws `pass` over the stencil-1 pixels; every fragment it keeps answers its
/// pixel and clears the stencil, every one it discards leaves it 1 for the next draw.
void draw_stencil_pass(const ShaderProgram& pass);
/// Switches the stencil test off again.
void end_prepass();

}  // namespace gridshadow
