#include "prepass.hpp"

#include <glad/gl.h>

#include "framebuffer.hpp"
#include "shader_program.hpp"

namespace gridshadow {

void draw_prepass(const Framebuffer& target, const ShaderProgram& prepass) {
    target.clear_stencil(1);
    glEnable(GL_STENCIL_TEST);
    glStencilMask(0xFF);
    glStencilFunc(GL_ALWAYS, 0, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    prepass.use();
    glDrawArrays(GL_TRIANGLES, 0, 3);
    // llvmpipe skips every group of 8 pixels whose early stencil test fails before shading it.
    glStencilFunc(GL_EQUAL, 1, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
}

void draw_stencil_pass(const ShaderProgram& pass) {
    glStencilOp(GL_KEEP, GL_KEEP, GL_ZERO);
    pass.use();
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
}

void end_prepass() { glDisable(GL_STENCIL_TEST); }

}  // namespace gridshadow
