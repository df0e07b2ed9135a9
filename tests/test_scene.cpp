// Scenes: mesh files on a generated ground, JSON scene files with strict validation.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "error.hpp"
#include "scene.hpp"

namespace gridshadow {
namespace {

const std::filesystem::path kMeshes = std::filesystem::path(GRIDSHADOW_SOURCE_DIR) / "meshes";

// One directory per test: CTest runs the tests of this file as parallel processes, and one
// rewriting cube.obj while another reads it was a flaky "empty file".
std::filesystem::path test_dir() {
    return std::filesystem::path(::testing::TempDir()) /
           (std::string("scene_tests_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
}

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
    const auto dir = test_dir();
    std::filesystem::create_directories(dir);
    std::filesystem::copy_file(kMeshes / "cube.obj", dir / "cube.obj",
                               std::filesystem::copy_options::overwrite_existing);
    const auto p = dir / name;
    std::ofstream(p) << text;
    return p;
}

std::string error_of(const std::filesystem::path& p) {
    try {
        (void)load_scene_input(p, {});
    } catch (const InputError& e) {
        return e.what();
    }
    return {};
}

TEST(Scene, MeshStandsOnAGroundThatReceivesOnly) {
    const LoadedScene s = load_scene_input(kMeshes / "cube.obj", {});
    ASSERT_EQ(s.geometry.triangles.size(), 14u);
    EXPECT_EQ(s.ground_triangles, 2u);
    EXPECT_EQ(s.triangles_in, 12u);
    for (std::size_t i = 0; i < 12; ++i) EXPECT_EQ(s.geometry.caster[i], 1);
    EXPECT_EQ(s.geometry.caster[12], 0);
    EXPECT_EQ(s.geometry.caster[13], 0);
    for (const glm::vec3& v : s.geometry.triangles[12]) EXPECT_EQ(v.z, 0.0f);
    // The ground faces up (counter-clockwise from above).
    const Triangle& g = s.geometry.triangles[12];
    EXPECT_GT(glm::cross(g[1] - g[0], g[2] - g[0]).z, 0.0f);
    const LoadedScene bare = load_scene_input(kMeshes / "cube.obj", {.up = UpAxis::z, .ground = false});
    EXPECT_EQ(bare.geometry.triangles.size(), 12u);
}

TEST(Scene, UpYTurnsYIntoZ) {
    const LoadedScene s = load_scene_input(kMeshes / "cube.obj", {.up = UpAxis::y, .ground = false});
    // The cube spans z in [0,1] in the file; with Y-up it must span y in [-1,0] and z in [-0.5,0.5].
    EXPECT_NEAR(s.bounds_min.z, -0.5f, 1e-6f);
    EXPECT_NEAR(s.bounds_max.z, 0.5f, 1e-6f);
    EXPECT_NEAR(s.bounds_min.y, -1.0f, 1e-6f);
    EXPECT_NEAR(s.bounds_max.y, 0.0f, 1e-6f);
}

TEST(Scene, FiveCubesScene) {
    const LoadedScene s = load_scene_input(kMeshes / "five_cubes.json", {});
    EXPECT_EQ(s.triangles_in, 60u);
    EXPECT_EQ(s.geometry.triangles.size(), 62u);
    EXPECT_EQ(s.degenerate_removed, 0u);
}

TEST(Scene, TransformsApplyScaleRotateTranslate) {
    const auto p = write_temp("t.json", R"({"meshes": [{"file": "cube.obj", "scale": 2,
        "rotate": [0, 0, 90], "translate": [10, 0, 0], "caster": false}], "ground": false})");
    const LoadedScene s = load_scene_input(p, {});
    ASSERT_EQ(s.geometry.triangles.size(), 12u);
    EXPECT_EQ(s.geometry.caster[0], 0);
    EXPECT_NEAR(s.bounds_min.x, 9.0f, 1e-5f);
    EXPECT_NEAR(s.bounds_max.x, 11.0f, 1e-5f);
    EXPECT_NEAR(s.bounds_max.z, 2.0f, 1e-5f);
}

TEST(Scene, StrictSchemaErrorsNameFileAndKey) {
    struct Case {
        const char* json;
        const char* keyword;
    };
    for (const Case& c : {
             Case{R"({"meshes": [{"file": "cube.obj", "colour": 1}]})", "unknown key 'colour'"},
             Case{R"({"meshes": [{"file": "cube.obj"}], "lights": []})", "unknown key 'lights'"},
             Case{R"({"meshes": [{"file": "nope.obj"}]})", "nope.obj"},
             Case{R"({"meshes": [{"file": "cube.obj", "scale": 0}]})", "zero scale"},
             Case{R"({"meshes": [{"file": "cube.obj", "rotate": [1, 2]}]})", "rotate"},
             Case{R"({"meshes": [{"file": "cube.obj", "translate": [1, "a", 2]}]})", "translate"},
             Case{R"({"meshes": [{"file": "cube.obj", "up": "x"}]})", "up"},
             Case{R"({"meshes": []})", "non-empty"},
             Case{R"({"meshes": [{"file": "cube.obj"}] )", "not valid JSON"},
             Case{R"({"meshes": [{"file": "cube.obj"}], "ground": {"size": -1}})", "ground.size"},
         }) {
        const auto p = write_temp("bad.json", c.json);
        const std::string why = error_of(p);
        EXPECT_NE(why.find(c.keyword), std::string::npos) << c.json << " -> '" << why << "'";
        EXPECT_NE(why.find(".json"), std::string::npos) << why;
        EXPECT_EQ(why.find('\n'), std::string::npos) << "one line: " << why;
    }
}

// Coordinates whose squares overflow float broke the grid margin and diagonal (found by the mesh
// fuzz targets: a vertex at 4.5e30 gave an infinite margin, NaN resolutions, and a build that
// spent minutes in CGAL's exact arithmetic). Beyond 2^60 the scene is refused, file named.
TEST(Scene, CoordinatesBeyondTwoToTheSixtyAreRefused) {
    const auto dir = test_dir();
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "far.obj") << "v 0 0 0\nv 4.5e30 0 0\nv 0 1 0\nf 1 2 3\n";
    const std::string plain = error_of(dir / "far.obj");
    EXPECT_EQ(plain.rfind((dir / "far.obj").string() + ": vertex", 0), 0u) << plain;
    EXPECT_NE(plain.find("2^60"), std::string::npos) << plain;
    // Within the limit in the file, beyond it once scaled: named as the scene's mesh.
    const auto scene = write_temp("scaled.json", R"({"meshes": [{"file": "cube.obj", "scale": 1e30}]})");
    const std::string scaled = error_of(scene);
    EXPECT_NE(scaled.find("scaled.json: meshes[0]: "), std::string::npos) << scaled;
    EXPECT_NE(scaled.find("in world space"), std::string::npos) << scaled;
    // A ground plane that would reach beyond it.
    std::ofstream(dir / "wide.obj") << "v -1e18 0 0\nv 1e18 0 0\nv 0 1 0\nf 1 2 3\n";
    const std::string ground = error_of(dir / "wide.obj");
    EXPECT_NE(ground.find("ground plane"), std::string::npos) << ground;
    MeshSceneOptions no_ground;
    no_ground.ground = false;
    EXPECT_NO_THROW((void)load_scene_input(dir / "wide.obj", no_ground));
}

}  // namespace
}  // namespace gridshadow
