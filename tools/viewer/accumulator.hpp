#pragma once
// An area light's image converging in the viewer: while camera and light are still, each frame
// takes the next samples of every pixel's sequence (ShadowRenderer::set_first_sample) and its
// colour joins the running mean here. The colour is linear in the pixel's visibility
// (shade.frag), so the mean of k frames of N samples is the frame of k N samples, up to the
// frames' 8-bit rounding.

#include "shader_program.hpp"

namespace gridshadow::viewer {

class Accumulator {
public:
    Accumulator();
    ~Accumulator();
    Accumulator(const Accumulator&) = delete;
    Accumulator& operator=(const Accumulator&) = delete;

    /// Starts again: the next add() replaces the mean.
    void restart() { frames_ = 0; }
    /// Adds the RGBA8 texture `color` (width x height) as one more frame of the mean.
    void add(unsigned color, int width, int height);
    /// The mean so far (RGBA32F, the last add's size), for ImageDisplay.
    [[nodiscard]] unsigned texture() const { return texture_; }
    [[nodiscard]] int frames() const { return frames_; }

private:
    ShaderProgram program_;
    unsigned fbo_ = 0, texture_ = 0, vao_ = 0;
    int width_ = 0, height_ = 0, frames_ = 0;
};

}  // namespace gridshadow::viewer
