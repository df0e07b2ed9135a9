#include "image_display.hpp"

#include <glad/gl.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "display_colors.hpp"

namespace gridshadow::viewer {
namespace {


// GS_RAMP_STOPS and GS_HEAT_BACKGROUND_DIM come from the C++ side, the ramp (cost_heatmap.hpp)
// and mask colours (display_colors.hpp) as uniforms, so the HUD legends and gridshadow-render
// --heatmap show exactly these colours.
constexpr const char* kFragment = R"(#version 330 core
uniform sampler2D u_color;
uniform usampler2D u_shadow;
uniform usampler2D u_cost;
uniform vec2 u_viewport;
uniform int u_mode;  // 0 image, 1 mask, 2 cost
uniform int u_cost_channel;
uniform float u_cost_max;
uniform int u_cost_log;
uniform vec3 u_ramp[GS_RAMP_STOPS];
uniform vec3 u_mask[5];
out vec4 o_color;

vec3 ramp(float t) {
    float x = clamp(t, 0.0, 1.0) * float(GS_RAMP_STOPS - 1);
    int i = min(int(x), GS_RAMP_STOPS - 2);
    return mix(u_ramp[i], u_ramp[i + 1], x - float(i));
}

void main() {
    ivec2 size = textureSize(u_color, 0);
    // Nearest texel: exact 1:1 when the image has the viewport's size.
    ivec2 p = clamp(ivec2(gl_FragCoord.xy * vec2(size) / u_viewport), ivec2(0), size - 1);
    vec3 c = texelFetch(u_color, p, 0).rgb;
    if (u_mode == 1) {
        uint s = texelFetch(u_shadow, p, 0).r;
        c = u_mask[s == 255u ? 4 : int(min(s, 3u))];
    } else if (u_mode == 2) {
        uint s = texelFetch(u_shadow, p, 0).r;
        if (s == 255u) {
            c *= GS_HEAT_BACKGROUND_DIM;  // no geometry, no ray
        } else {
            uvec2 k = texelFetch(u_cost, p, 0).rg;
            float v = float(u_cost_channel == 0 ? k.x : k.y);
            float m = max(u_cost_max, 1.0);
            c = ramp(u_cost_log != 0 ? log(1.0 + v) / log(1.0 + m) : v / m);
        }
    }
    o_color = vec4(c, 1.0);
}
)";

}  // namespace

ImageDisplay::ImageDisplay() {
    ProgramSources src;
    src.label = "viewer display";
    src.vertex = {{"display.vert", kFullscreenVertex}};
    src.fragment = {{"display.frag", kFragment}};
    src.defines = fmt::format("#define GS_RAMP_STOPS {}\n#define GS_HEAT_BACKGROUND_DIM {:.9g}\n", kHeatRamp.size(), kHeatBackgroundDim);
    program_ = ShaderProgram(src);
    program_.use();
    program_.set("u_color", 0);
    program_.set("u_shadow", 1);
    program_.set("u_cost", 2);
    for (std::size_t i = 0; i < kHeatRamp.size(); ++i)
        program_.set(fmt::format("u_ramp[{}]", i), kHeatRamp[i]);
    for (std::size_t i = 0; i < kMaskColors.size(); ++i)
        program_.set(fmt::format("u_mask[{}]", i), kMaskColors[i]);
    glGenVertexArrays(1, &vao_);
}

ImageDisplay::~ImageDisplay() { glDeleteVertexArrays(1, &vao_); }

void ImageDisplay::draw(const FrameTextures& frame, DisplayMode mode, const CostScale& scale,
                        glm::ivec2 viewport) const {
    if (mode == DisplayMode::cost && frame.cost == 0) mode = DisplayMode::image;
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, viewport.x, viewport.y);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_SCISSOR_TEST);
    program_.use();
    program_.set("u_viewport", glm::vec2(viewport));
    program_.set("u_mode", static_cast<int>(mode));
    program_.set("u_cost_channel", scale.channel == CostChannel::cells ? 0 : 1);
    program_.set("u_cost_max", scale.max);
    program_.set("u_cost_log", scale.log ? 1 : 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, frame.color);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, frame.shadow);
    glActiveTexture(GL_TEXTURE2);
    glBindTexture(GL_TEXTURE_2D, frame.cost);
    glActiveTexture(GL_TEXTURE0);
    glBindVertexArray(vao_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
}

}  // namespace gridshadow::viewer
