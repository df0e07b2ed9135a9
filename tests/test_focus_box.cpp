// focus_box.hpp: which casters are big, the box of all the others, and where it does not pay.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>

#include <fmt/format.h>

#include "focus_box.hpp"
#include "grid_builder.hpp"
#include "scene.hpp"

namespace gridshadow {
namespace {

const std::string kSource = GRIDSHADOW_SOURCE_DIR;

GridScene grid_scene(SceneGeometry geometry) {
    BuildReport report;
    GridScene gs;
    gs.grid = build_grid(geometry, BuildOptions{}, report);
    gs.scene = std::move(geometry);
    return gs;
}

GridScene loaded(const std::string& file) { return grid_scene(load_scene_input(kSource + file, {}).geometry); }

glm::vec3 tri_lo(const Triangle& t) { return glm::min(glm::min(t[0], t[1]), t[2]); }
glm::vec3 tri_hi(const Triangle& t) { return glm::max(glm::max(t[0], t[1]), t[2]); }

// The roof and the ground of tests/scenes/roof_stadium.json span most of the grid; the teapot
// under them does not.
TEST(FocusBox, BigCastersAreTheOnesSpanningTheGridAndTheBoxHoldsTheRest) {
    const GridScene gs = loaded("/tests/scenes/roof_stadium.json");
    const std::optional<FocusBox> f = find_focus_box(gs);
    ASSERT_TRUE(f);
    const GridLevel& c = gs.grid.coarse;
    const glm::vec3 extent = cell_min_corner(c, c.resolution) - c.origin;
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    std::vector<uint32_t> spanning;
    for (uint32_t i = 0; i < gs.scene.triangles.size(); ++i) {
        if (!gs.scene.caster[i]) continue;
        const Triangle& t = gs.scene.triangles[i];
        const glm::vec3 span = tri_hi(t) - tri_lo(t);
        const int wide = (span.x >= 0.5f * extent.x) + (span.y >= 0.5f * extent.y) + (span.z >= 0.5f * extent.z);
        if (wide >= 2) {
            spanning.push_back(i);
        } else {
            lo = glm::min(lo, tri_lo(t));
            hi = glm::max(hi, tri_hi(t));
        }
    }
    EXPECT_EQ(spanning.size(), 4u);  // the roof's two triangles and the ground's
    EXPECT_EQ(f->big, spanning);
    // Every other caster inside, by exactly the margin the shader's clip relies on.
    const float margin = 2.0f * gs.grid.delta;
    for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(f->lo[a], lo[a] - margin);
        EXPECT_EQ(f->hi[a], hi[a] + margin);
    }
    EXPECT_LT((f->hi.x - f->lo.x) * (f->hi.y - f->lo.y), 0.01f * extent.x * extent.y);
}

TEST(FocusBox, NoneWithoutBigCasters) {
    EXPECT_FALSE(find_focus_box(loaded("/meshes/teapot.obj")));
    EXPECT_FALSE(find_focus_box(loaded("/meshes/five_cubes.json")));  // its ground only receives
}

TEST(FocusBox, NoneWithMoreBigCastersThanThePrepassTests) {
    SceneGeometry g = load_scene_input(kSource + "/tests/scenes/roof_stadium.json", {}).geometry;
    // A fifth big caster: the roof's first triangle once more, a little lower.
    const auto roof = std::find_if(g.triangles.begin(), g.triangles.end(),
                                   [](const Triangle& t) { return t[0].z == 5.0f && t[1].z == 5.0f; });
    ASSERT_NE(roof, g.triangles.end());
    Triangle lower = *roof;
    for (glm::vec3& v : lower) v.z = 4.0f;
    g.triangles.insert(g.triangles.begin(), lower);
    g.caster.insert(g.caster.begin(), 1);
    const GridScene gs = grid_scene(std::move(g));
    EXPECT_FALSE(find_focus_box(gs));
}

// More small casters than a budget, so the scene gets a grid (one cell would need no focus box).
void add_small_casters(SceneGeometry& g, glm::vec3 at, int n) {
    for (int i = 0; i < n; ++i) {
        const glm::vec3 p = at + glm::vec3(0.01f * static_cast<float>(i), 0.0f, 0.0f);
        g.triangles.push_back({p, p + glm::vec3(0.2f, 0, 0), p + glm::vec3(0, 0.2f, 0.05f)});
        g.caster.push_back(1);
    }
}

TEST(FocusBox, NoneWhereTheOtherCastersFillTheGrid) {
    SceneGeometry g;
    // A big ground and small casters at opposite corners above it: their box is the grid's.
    g.triangles = {{glm::vec3(0, 0, 0), glm::vec3(10, 0, 0), glm::vec3(10, 10, 0)}};
    g.caster = {1};
    SceneGeometry corner = g;
    add_small_casters(g, glm::vec3(0.1f, 0.1f, 2.0f), 30);
    add_small_casters(g, glm::vec3(9.0f, 9.5f, 3.0f), 30);
    EXPECT_FALSE(find_focus_box(grid_scene(g)));
    // The same ground with all of them near one corner: a focus box, the ground its big caster.
    add_small_casters(corner, glm::vec3(0.1f, 0.1f, 2.0f), 30);
    add_small_casters(corner, glm::vec3(0.5f, 0.5f, 3.0f), 30);
    const std::optional<FocusBox> f = find_focus_box(grid_scene(corner));
    ASSERT_TRUE(f);
    EXPECT_EQ(f->big, std::vector<uint32_t>{0});
    // One cell (all of them within a budget): no walk to save, no focus box.
    SceneGeometry few = g;
    few.triangles.resize(5);
    few.caster.resize(5);
    EXPECT_FALSE(find_focus_box(grid_scene(few)));
}

// The shader gets every constant as its exact bits (a decimal literal could round elsewhere).
TEST(FocusBox, DefinesCarryTheExactBits) {
    const GridScene gs = loaded("/tests/scenes/roof_stadium.json");
    const std::optional<FocusBox> f = find_focus_box(gs);
    ASSERT_TRUE(f);
    const std::string d = focus_defines(f, gs.scene);
    EXPECT_NE(d.find(fmt::format("#define GS_FOCUS_BIG_IDS int[]({}, {}, {}, {})\n", f->big[0], f->big[1], f->big[2], f->big[3])),
              std::string::npos);
    EXPECT_NE(d.find(fmt::format("uintBitsToFloat({}u)", std::bit_cast<uint32_t>(f->lo.x))), std::string::npos);
    const Triangle& t = gs.scene.triangles[f->big[3]];
    EXPECT_NE(d.find(fmt::format("uintBitsToFloat({}u)", std::bit_cast<uint32_t>(t[2].z))), std::string::npos);
    EXPECT_EQ(focus_defines(std::nullopt, gs.scene), "");
}

}  // namespace
}  // namespace gridshadow
