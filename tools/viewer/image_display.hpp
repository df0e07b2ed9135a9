#pragma once
// Shows the renderer's last frame in the window: a full-screen triangle that fetches the colour
// image, the raw shadow mask or the traversal-cost heatmap from the renderer's own textures (no
// read-back), into the default framebuffer.

#include <glm/vec2.hpp>

#include "cost_heatmap.hpp"
#include "shader_program.hpp"

namespace gridshadow::viewer {

/// GLSL 3.30 vertex shader of one triangle covering the viewport (no vertex buffer): the display's
/// and the accumulator's.
inline constexpr const char* kFullscreenVertex = R"(#version 330 core
void main() {
    vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)";

/// What the window shows of the frame.
enum class DisplayMode { image, mask, cost };

/// The textures of one frame (GL_TEXTURE_2D names from ShadowRenderer).
struct FrameTextures {
    unsigned color = 0;   ///< RGBA8
    unsigned shadow = 0;  ///< R8UI shadow codes
    unsigned cost = 0;    ///< RG32UI (cells visited, triangles tested); 0 without counters
};

class ImageDisplay {
public:
    /// Compiles the display program; needs a current context.
    ImageDisplay();
    ~ImageDisplay();
    ImageDisplay(const ImageDisplay&) = delete;
    ImageDisplay& operator=(const ImageDisplay&) = delete;

    /// Draws `mode` of `frame` over the whole default framebuffer of `viewport` pixels. An image
    /// of another size (while a resize settles) is stretched by nearest texel, so an image of the
    /// window's size appears pixel for pixel. Falls back to the colour image without counters.
    void draw(const FrameTextures& frame, DisplayMode mode, const CostScale& scale,
              glm::ivec2 viewport) const;

private:
    ShaderProgram program_;
    unsigned vao_ = 0;
};

}  // namespace gridshadow::viewer
