// The cost heatmap and its SIMD-group view (tools/cost_heatmap.hpp): the groups are the ones
// llvmpipe really runs together (probed through its loop limiter), the colours are the ramp's.
#include <glad/gl.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <random>

#include "cost_heatmap.hpp"
#include "framebuffer.hpp"
#include "gl_check.hpp"
#include "gl_context.hpp"
#include "loop_cap.hpp"
#include "shader_program.hpp"

namespace gridshadow {
namespace {

FrameImages frame_of(int w, int h) {
    FrameImages f;
    f.width = w;
    f.height = h;
    const auto n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    f.rgba.assign(n * 4, 200);
    f.shadow.assign(n, 0);
    f.cost.assign(n * 2, 0);
    return f;
}

// The wrong alignment: groups of two rows counted from the top row, as an image reads, where
// the driver pairs window rows from the bottom (y up). Differs only where the height is odd.
std::vector<uint32_t> top_aligned_group_cost(const FrameImages& f) {
    std::vector<uint32_t> out(f.cost.size());
    const int w = f.width, h = f.height;
    for (int r = 0; r < h; ++r)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 2; ++c) {
                uint32_t m = 0;
                for (int r2 = r / 2 * 2; r2 < std::min(h, r / 2 * 2 + 2); ++r2)
                    for (int x2 = x / 4 * 4; x2 < std::min(w, x / 4 * 4 + 4); ++x2)
                        m = std::max(m, f.cost[static_cast<std::size_t>((r2 * w + x2) * 2 + c)]);
                out[static_cast<std::size_t>((r * w + x) * 2 + c)] = m;
            }
    return out;
}

// Each pixel's group, pairwise from the definition (4 columns, 2 window rows, y up), against
// simd_group_cost on random counters; the top-aligned variant must disagree where the height is
// odd, or this test could not tell the two apart.
TEST(CostHeatmap, GroupCostIsTheMostOfEachFourByTwoWindowBlock) {
    std::mt19937 rng(7);
    for (const auto& [w, h] : {std::pair{8, 8}, {13, 7}, {5, 3}, {1, 1}, {4, 9}}) {
        SCOPED_TRACE(::testing::Message() << w << "x" << h);
        FrameImages f = frame_of(w, h);
        for (uint32_t& v : f.cost) v = rng() % 1000;
        const std::vector<uint32_t> got = simd_group_cost(f);
        for (int r = 0; r < h; ++r)
            for (int x = 0; x < w; ++x)
                for (int c = 0; c < 2; ++c) {
                    uint32_t want = 0;
                    for (int r2 = 0; r2 < h; ++r2) {
                        for (int x2 = 0; x2 < w; ++x2) {
                            if (x2 / 4 == x / 4 && (h - 1 - r2) / 2 == (h - 1 - r) / 2)
                                want = std::max(want, f.cost[static_cast<std::size_t>((r2 * w + x2) * 2 + c)]);
                        }
                    }
                    ASSERT_EQ(got[static_cast<std::size_t>((r * w + x) * 2 + c)], want) << "row " << r << " column " << x;
                }
        if (h % 2 == 1 && h > 1) {
            EXPECT_NE(top_aligned_group_cost(f), got);
        }
    }
    FrameImages none = frame_of(4, 4);
    none.cost.clear();
    EXPECT_THROW((void)simd_group_cost(none), std::invalid_argument);
}

TEST(CostHeatmap, ColoursFollowTheRampAndTheChannel) {
    FrameImages f = frame_of(4, 1);
    f.cost = {0, 9, 300, 0, 5, 5, 7, 7};  // (cells, triangles) per pixel
    f.shadow[3] = 255;                     // no geometry
    f.rgba[12] = 100;
    CostScale s;
    s.channel = CostChannel::triangles;
    s.max = 256.0f;
    const std::vector<uint8_t> img = cost_heatmap(f, f.cost, s);
    auto rgb = [&](int i) { return glm::ivec3(img[i * 4], img[i * 4 + 1], img[i * 4 + 2]); };
    auto want = [](float t) { return glm::ivec3(glm::round(heat_color(t) * 255.0f)); };
    EXPECT_EQ(rgb(0), want(cost_to_ramp(9.0f, s)));
    EXPECT_EQ(rgb(1), want(0.0f)) << "a pixel's cells must not colour the triangle channel";
    EXPECT_EQ(rgb(1), glm::ivec3(glm::round(kHeatRamp.front() * 255.0f)));
    EXPECT_EQ(rgb(3).x, static_cast<int>(std::lround(100 * kHeatBackgroundDim))) << "no geometry: the frame, dimmed";
    s.channel = CostChannel::cells;
    const std::vector<uint8_t> cells = cost_heatmap(f, f.cost, s);
    EXPECT_EQ(glm::ivec3(cells[4], cells[5], cells[6]), glm::ivec3(glm::round(kHeatRamp.back() * 255.0f)))
        << "300 cells is above the top of the ramp";
    EXPECT_EQ(img[3], 255);
    EXPECT_FLOAT_EQ(cost_to_ramp(255.0f, {CostChannel::cells, 255.0f, true}), 1.0f);
    EXPECT_FLOAT_EQ(cost_to_ramp(64.0f, {CostChannel::cells, 128.0f, false}), 0.5f);
}

// llvmpipe's loop limiter counts the iterations of an invocation's loops together (loop_cap.hpp):
// a probe pixel iterates kN times in a first loop and every other pixel kN times in a second, so
// the second loop is cut short exactly for the pixels that share the probe's invocation. Those,
// with the probe, must be the group simd_group_cost charges the probe's work to (at the edges of
// the frame a group may hold the probe alone: (12, 6) has no mates).
TEST(CostHeatmap, SimdGroupsAreTheOnesLlvmpipeRuns) {
    const std::unique_ptr<GlContext> context = create_context({});
    if (!has_simd_groups_of_4x2(context->description()))
        GTEST_SKIP() << context->description() << " does not run llvmpipe's 4x2 groups";
    constexpr int kN = 40000;
    static_assert(kN < kGallivmLoopCap && 2 * kN > kGallivmLoopCap);
    ProgramSources src;
    src.label = "simd group probe";
    src.vertex = {{"probe.vert", R"(#version 330 core
void main() {
    vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
})"}};
    src.fragment = {{"probe.frag", R"(#version 330 core
uniform ivec2 u_probe;
uniform int u_n;
out uint o_count;
void main() {
    bool probe = ivec2(gl_FragCoord.xy) == u_probe;
    int first = probe ? u_n : 0, second = probe ? 0 : u_n, a = 0, b = 0;
    for (int i = 0; i < first; ++i) a++;
    for (int i = 0; i < second; ++i) b++;
    o_count = uint(a + b);
})"}};
    const ShaderProgram program(src);
    const int w = 13, h = 7;  // an odd height tells bottom-up pairs of rows from top-down ones
    const Framebuffer fb(w, h, {GL_R32UI}, false);
    GLuint vao = 0;
    glGenVertexArrays(1, &vao);
    int told_apart = 0;
    std::size_t mates = 0;  // pixels cut short, over all probes
    for (const glm::ivec2 probe : {glm::ivec2(0, 0), glm::ivec2(3, 1), glm::ivec2(5, 2), glm::ivec2(6, 5),
                                   glm::ivec2(12, 6), glm::ivec2(9, 3)}) {
        SCOPED_TRACE(::testing::Message() << "probe at window (" << probe.x << ", " << probe.y << ")");
        fb.clear();
        program.use();
        program.set("u_probe", probe);
        program.set("u_n", kN);
        glBindVertexArray(vao);
        glDrawArrays(GL_TRIANGLES, 0, 3);
        gl_check("simd group probe");
        const std::vector<uint32_t> counts = fb.read_color<uint32_t>(0);
        FrameImages f = frame_of(w, h);
        const std::size_t at = static_cast<std::size_t>((h - 1 - probe.y) * w + probe.x);
        f.cost[at * 2] = 1;
        const std::vector<uint32_t> model = simd_group_cost(f);
        for (std::size_t i = 0; i < counts.size(); ++i) {
            ASSERT_LE(counts[i], static_cast<uint32_t>(kN));
            const bool cut = counts[i] < static_cast<uint32_t>(kN);
            mates += cut;
            EXPECT_EQ(cut || i == at, model[i * 2] == 1) << "pixel row " << i / w << " column " << i % w;
        }
        told_apart += top_aligned_group_cost(f) != model;
    }
    EXPECT_GT(mates, 0u) << "no pixel was cut: the limiter did not show any group";
    EXPECT_GT(told_apart, 0) << "no probe tells the alignments apart";
    glDeleteVertexArrays(1, &vao);
}

}  // namespace
}  // namespace gridshadow
