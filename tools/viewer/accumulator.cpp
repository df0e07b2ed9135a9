#include "accumulator.hpp"

#include <glad/gl.h>

#include "image_display.hpp"  // kFullscreenVertex

namespace gridshadow::viewer {
namespace {

// The new frame; blending with constant alpha 1 / (k + 1) keeps the running mean.
constexpr const char* kFragment = R"(#version 330 core
uniform sampler2D u_frame;
out vec4 o_color;
void main() { o_color = texelFetch(u_frame, ivec2(gl_FragCoord.xy), 0); }
)";

}  // namespace

Accumulator::Accumulator() {
    ProgramSources src;
    src.label = "viewer accumulator";
    src.vertex = {{"accumulate.vert", kFullscreenVertex}};
    src.fragment = {{"accumulate.frag", kFragment}};
    program_ = ShaderProgram(src);
    program_.use();
    program_.set("u_frame", 0);
    glGenVertexArrays(1, &vao_);
    glGenFramebuffers(1, &fbo_);
    glGenTextures(1, &texture_);
}

Accumulator::~Accumulator() {
    glDeleteTextures(1, &texture_);
    glDeleteFramebuffers(1, &fbo_);
    glDeleteVertexArrays(1, &vao_);
}

void Accumulator::add(unsigned color, int width, int height) {
    if (width != width_ || height != height_) {
        glBindTexture(GL_TEXTURE_2D, texture_);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width, height, 0, GL_RGBA, GL_FLOAT, nullptr);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
        width_ = width;
        height_ = height;
        frames_ = 0;
    }
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glViewport(0, 0, width, height);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_STENCIL_TEST);
    glEnable(GL_BLEND);
    glBlendColor(0.0f, 0.0f, 0.0f, 1.0f / static_cast<float>(frames_ + 1));
    glBlendFunc(GL_CONSTANT_ALPHA, GL_ONE_MINUS_CONSTANT_ALPHA);
    program_.use();
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, color);
    glBindVertexArray(vao_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDisable(GL_BLEND);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    ++frames_;
}

}  // namespace gridshadow::viewer
