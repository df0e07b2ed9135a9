#include <glad/gl.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "embedded_test_shaders.hpp"
#include "framebuffer.hpp"
#include "gl_check.hpp"
#include "gl_test_context.hpp"
#include "gpu_timer.hpp"
#include "shader_loader.hpp"
#include "shader_program.hpp"

namespace gridshadow {
namespace {

constexpr int width = 64;
constexpr int height = 32;  // not square, so swapped axes would show

ShaderProgram triangle_id_program() {
    ProgramSources sources;
    sources.label = "triangle_ids";
    sources.vertex = load_shader_sources(test_shaders::embedded_file,
                                         {"prelude.glsl", "triangle_ids.vert"}, std::nullopt);
    sources.fragment = load_shader_sources(
        test_shaders::embedded_file, {"prelude.glsl", "common.glsl", "triangle_ids.frag"},
        std::nullopt);
    sources.defines = "#define GS_TAG_OFFSET 7\n";
    return ShaderProgram(sources);
}

/// Two triangles in clip space: #0 fills the top-left corner, #1 the bottom-right corner, so
/// a vertical or horizontal flip moves every id.
void draw_two_triangles() {
    const float positions[] = {
        -1.0f, 1.0f, 0.0f, 1.0f, -1.0f, 0.0f,   // #0: top-left
        1.0f, -1.0f, 1.0f, -0.5f, 0.5f, -1.0f,  // #1: bottom-right, a quarter of #0's size
    };
    GLuint vao = 0;
    GLuint vbo = 0;
    glGenVertexArrays(1, &vao);
    glGenBuffers(1, &vbo);
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, sizeof positions, positions, GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
    glDrawArrays(GL_TRIANGLES, 0, 6);
    glBindVertexArray(0);
    glDeleteBuffers(1, &vbo);
    glDeleteVertexArrays(1, &vao);
    gl_check("draw two triangles");
}

TEST(Framebuffer, IntegerAttachmentsReadBackExactlyWithTopRowFirst) {
    test::osmesa_context();
    const Framebuffer framebuffer(width, height, {GL_R32I, GL_R8UI, GL_RGBA8});
    ASSERT_EQ(framebuffer.color_count(), 3u);
    EXPECT_EQ(framebuffer.components(0), 1);
    EXPECT_EQ(framebuffer.components(2), 4);
    const ShaderProgram program = triangle_id_program();
    framebuffer.clear();
    framebuffer.clear_color(0, glm::ivec4(-1));
    program.set("u_tag", 200u);
    draw_two_triangles();

    const std::vector<std::int32_t> ids = framebuffer.read_color<std::int32_t>(0);
    const std::vector<std::uint8_t> tags = framebuffer.read_color<std::uint8_t>(1);
    const std::vector<std::uint8_t> colors = framebuffer.read_color<std::uint8_t>(2);
    ASSERT_EQ(ids.size(), static_cast<std::size_t>(width * height));
    ASSERT_EQ(tags.size(), ids.size());
    ASSERT_EQ(colors.size(), ids.size() * 4);
    auto id = [&](int row, int column) {
        return ids[static_cast<std::size_t>(row * width + column)];
    };
    auto tag = [&](int row, int column) {
        return tags[static_cast<std::size_t>(row * width + column)];
    };

    // Row 0 is the top of the image.
    EXPECT_EQ(id(0, 0), 0);
    EXPECT_EQ(id(2, 3), 0);
    EXPECT_EQ(id(height - 1, width - 1), 1);
    EXPECT_EQ(id(height - 3, width - 4), 1);
    EXPECT_EQ(id(0, width - 1), -1);
    EXPECT_EQ(id(height - 1, 0), -1);
    EXPECT_EQ(id(height / 2 + 2, width / 2), -1);
    EXPECT_EQ(tag(0, 0), 207);  // u_tag + GS_TAG_OFFSET from the injected defines
    EXPECT_EQ(tag(height - 1, width - 1), 207);
    EXPECT_EQ(tag(0, width - 1), 0);

    // #0 covers 1/8 of the image, #1 1/32 (give or take the pixels on their edges).
    int covered0 = 0;
    int covered1 = 0;
    for (const std::int32_t value : ids) {
        covered0 += value == 0;
        covered1 += value == 1;
    }
    EXPECT_GT(covered0, width * height / 8 - width);
    EXPECT_LT(covered0, width * height / 8 + width);
    EXPECT_GT(covered1, width * height / 32 - width);
    EXPECT_LT(covered1, width * height / 32 + width);

    const std::size_t top_left = 0;
    EXPECT_EQ(colors[top_left + 0], 255);
    EXPECT_EQ(colors[top_left + 1], 128);
    EXPECT_EQ(colors[top_left + 2], 0);
    EXPECT_EQ(colors[top_left + 3], 255);
    const std::vector<float> depth = framebuffer.read_depth();
    ASSERT_EQ(depth.size(), ids.size());
    EXPECT_FLOAT_EQ(depth[static_cast<std::size_t>(width - 1)], 1.0f);  // cleared, not drawn
    EXPECT_NO_THROW(gl_check("framebuffer test"));
}

TEST(Framebuffer, FloatAttachmentKeepsBitsAndOrientation) {
    test::osmesa_context();
    const Framebuffer framebuffer(3, 2, {GL_RGBA32F, GL_R32UI}, false);
    framebuffer.clear_color(0, glm::vec4(-0.0f, 1e-40f, 3.5f, -7.25f));
    framebuffer.clear_color(1, glm::uvec4(0xffffffffu));
    const std::vector<float> values = framebuffer.read_color<float>(0);
    ASSERT_EQ(values.size(), 3u * 2u * 4u);
    EXPECT_TRUE(std::signbit(values[0]));
    EXPECT_EQ(values[2], 3.5f);
    EXPECT_EQ(values[23], -7.25f);
    EXPECT_EQ(framebuffer.read_color<std::uint32_t>(1).at(5), 0xffffffffu);
}

TEST(Framebuffer, RejectsMismatchedReadTypesAndFormats) {
    test::osmesa_context();
    const Framebuffer framebuffer(2, 2, {GL_R32I, GL_RGBA32F}, false);
    EXPECT_THROW((void)framebuffer.read_color<float>(0), std::invalid_argument);
    EXPECT_THROW((void)framebuffer.read_color<std::uint32_t>(0), std::invalid_argument);
    EXPECT_THROW((void)framebuffer.read_color<std::uint8_t>(1), std::invalid_argument);
    EXPECT_THROW(framebuffer.clear_color(0, glm::vec4(0.0f)), std::invalid_argument);
    EXPECT_THROW(Framebuffer(2, 2, {GL_RGB8}), std::invalid_argument);
    EXPECT_THROW(Framebuffer(0, 2, {GL_R8}), std::invalid_argument);
    EXPECT_THROW((void)Framebuffer(2, 2, {GL_R8}, false).read_depth(), std::logic_error);
}

// What the renderer relies on to record positions only in the frames it reads them back from: an
// output whose draw buffer is off leaves its attachment untouched, and on again it is written.
TEST(Framebuffer, DisabledDrawBuffersKeepTheirContents) {
    test::osmesa_context();
    const Framebuffer framebuffer(width, height, {GL_R32I, GL_R8UI, GL_RGBA8});
    const ShaderProgram program = triangle_id_program();
    framebuffer.clear();
    framebuffer.clear_color(0, glm::ivec4(-1));
    framebuffer.clear_color(1, glm::uvec4(5u));
    EXPECT_THROW(framebuffer.set_draw_buffers({true, false}), std::invalid_argument);
    framebuffer.set_draw_buffers({true, false, true});
    program.set("u_tag", 200u);
    draw_two_triangles();
    const std::vector<std::int32_t> ids = framebuffer.read_color<std::int32_t>(0);
    const std::vector<std::uint8_t> tags = framebuffer.read_color<std::uint8_t>(1);
    EXPECT_EQ(ids[0], 0);            // top-left: triangle #0 was drawn
    EXPECT_EQ(tags[0], 5u);          // ... but its tag output was discarded
    // A clear of the attachment whose draw buffer is off still clears it (GL indexes colour
    // clears by draw buffer, so the clear enables them all again) ...
    framebuffer.clear_color(1, glm::uvec4(9u));
    EXPECT_EQ(framebuffer.read_color<std::uint8_t>(1)[0], 9u);
    framebuffer.clear_color(0, glm::ivec4(-2));
    EXPECT_EQ(framebuffer.read_color<std::int32_t>(0)[0], -2);
    framebuffer.set_draw_buffers({false, true, false});  // ... and set_draw_buffers turns them off
    framebuffer.clear_depth(1.0f);
    draw_two_triangles();
    EXPECT_EQ(framebuffer.read_color<std::uint8_t>(1)[0], 207u);
    EXPECT_EQ(framebuffer.read_color<std::int32_t>(0)[0], -2);
    EXPECT_THROW(Framebuffer(2, 2, {GL_R8}, false).clear_depth(1.0f), std::logic_error);
}

// The stencil buffer the pre-passes mark pixels in, with or without a depth buffer beside it.
TEST(Framebuffer, StencilClearsPerScissorAndReadsBack) {
    test::osmesa_context();
    for (const bool depth : {false, true}) {
        SCOPED_TRACE(depth ? "depth + stencil" : "stencil only");
        const Framebuffer framebuffer(4, 4, {GL_R8UI}, depth, true);
        ASSERT_TRUE(framebuffer.has_stencil());
        framebuffer.clear_color(0, glm::uvec4(7u));
        framebuffer.clear_stencil(0);
        glEnable(GL_SCISSOR_TEST);
        glScissor(0, 0, 2, 4);  // the left half gets stencil 1
        framebuffer.clear_stencil(1);
        glDisable(GL_SCISSOR_TEST);
        std::vector<GLubyte> stencil(16);
        glReadPixels(0, 0, 4, 4, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE, stencil.data());
        for (int i = 0; i < 16; ++i) EXPECT_EQ(stencil[static_cast<std::size_t>(i)], i % 4 < 2 ? 1 : 0) << i;
    }
    const Framebuffer plain(2, 2, {GL_R8}, true);
    EXPECT_FALSE(plain.has_stencil());
    EXPECT_THROW(plain.clear_stencil(1), std::logic_error);
}

TEST(GpuTimer, MeasuresNonNegativeMilliseconds) {
    test::osmesa_context();
    const Framebuffer framebuffer(width, height, {GL_R32I, GL_R8UI, GL_RGBA8});
    const ShaderProgram program = triangle_id_program();
    GpuTimer timer;
    EXPECT_THROW(timer.end(), std::logic_error);
    EXPECT_THROW((void)timer.elapsed_ms(), std::logic_error);
    framebuffer.clear();
    program.set("u_tag", 1u);
    timer.begin();
    EXPECT_THROW(timer.begin(), std::logic_error);
    draw_two_triangles();
    timer.end();
    const double ms = timer.elapsed_ms();
    EXPECT_GE(ms, 0.0);
    EXPECT_LT(ms, 10'000.0);
    EXPECT_TRUE(timer.ready());
    EXPECT_NO_THROW(gl_check("gpu timer"));
}

}  // namespace
}  // namespace gridshadow
