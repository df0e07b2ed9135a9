// Scene formats through assimp: the hierarchy's transforms, instances, containers, the up axis,
// points and lines, caster names, and the scan's refusals, each against values computed here
// from the document written (not from the importer's own output).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <cstring>
#include <functional>
#include <tuple>

#include <glm/gtc/matrix_transform.hpp>

#include "error.hpp"
#include "gltf_writer.hpp"
#include "scene.hpp"
#include "scene_import.hpp"

namespace gridshadow {
namespace {

std::filesystem::path test_dir() {
    const auto d = std::filesystem::path(::testing::TempDir()) /
                   (std::string("scene_import_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(d);
    return d;
}

GltfMesh one_triangle(const std::string& name) {
    GltfMesh m;
    m.name = name;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.indices = {0, 1, 2};
    return m;
}

// A parent turned and scaled, two children placing the same mesh (an instance), a third
// placing another mesh; a lines mesh; a node outside the hierarchy's meshes.
GltfDocument hierarchy() {
    GltfDocument d;
    d.meshes = {one_triangle("tri"), box_mesh("box", {0, 0, 0}, {1, 2, 3}, glm::vec3(0.5f))};
    GltfMesh lines;
    lines.name = "wire";
    lines.mode = 1;
    lines.positions = {{0, 0, 0}, {5, 5, 5}, {1, 1, 1}};
    lines.indices = {0, 1, 1, 2};
    d.meshes.push_back(lines);
    const glm::mat4 parent = glm::scale(glm::rotate(glm::translate(glm::mat4(1.0f), {10, 0, 0}), glm::radians(90.0f), {0, 0, 1}),
                                        glm::vec3(2.0f));
    d.nodes = {{"root", parent, std::nullopt, {1, 2, 3, 4}},
               {"a", glm::translate(glm::mat4(1.0f), {0, 0, 1}), 0, {}},
               {"b", glm::translate(glm::mat4(1.0f), {0, 0, 2}), 0, {}},
               {"floor", glm::mat4(1.0f), 1, {}},
               {"guide", glm::mat4(1.0f), 2, {}}};
    return d;
}

// The triangles the document places, computed from its matrices: what every container must give.
std::vector<Triangle> expected(const GltfDocument& d) {
    std::vector<Triangle> out;
    std::vector<std::pair<std::size_t, glm::mat4>> stack;
    for (std::size_t r : {std::size_t{0}}) stack.emplace_back(r, glm::mat4(1.0f));
    while (!stack.empty()) {
        const auto [n, above] = stack.back();
        stack.pop_back();
        const glm::mat4 world = above * d.nodes[n].matrix;
        if (d.nodes[n].mesh && d.meshes[*d.nodes[n].mesh].mode == 4) {
            const GltfMesh& m = d.meshes[*d.nodes[n].mesh];
            for (std::size_t i = 0; i < m.indices.size(); i += 3) {
                Triangle t;
                for (int k = 0; k < 3; ++k) t[k] = glm::vec3(world * glm::vec4(m.positions[m.indices[i + k]], 1.0f));
                out.push_back(t);
            }
        }
        for (std::size_t c : d.nodes[n].children) stack.emplace_back(c, world);
    }
    return out;
}

// Triangles as sorted vertex lists, compared within a float rounding of the transforms.
bool same_triangles(std::vector<Triangle> a, std::vector<Triangle> b, float tol) {
    if (a.size() != b.size()) return false;
    const auto key = [](const Triangle& t) {
        glm::vec3 c = (t[0] + t[1] + t[2]) / 3.0f;
        return std::tuple(std::round(c.x * 64), std::round(c.y * 64), std::round(c.z * 64));
    };
    const auto order = [&](const Triangle& x, const Triangle& y) { return key(x) < key(y); };
    std::sort(a.begin(), a.end(), order);
    std::sort(b.begin(), b.end(), order);
    for (std::size_t i = 0; i < a.size(); ++i)
        for (int k = 0; k < 3; ++k)
            if (glm::length(a[i][k] - b[i][k]) > tol) return false;
    return true;
}

TEST(SceneImport, HierarchyInstancesAndLinesInEveryContainer) {
    const GltfDocument doc = hierarchy();
    const std::vector<Triangle> want = expected(doc);
    ASSERT_EQ(want.size(), 2u + 12u);
    for (const auto& [container, name] : {std::pair{GltfContainer::glb, "h.glb"}, std::pair{GltfContainer::embedded, "h.gltf"},
                                          std::pair{GltfContainer::external, "hx.gltf"}}) {
        SCOPED_TRACE(name);
        const auto path = test_dir() / name;
        write_gltf(path, gltf_parts(doc), container);
        ASSERT_TRUE(is_assimp_path(path));
        const ImportedScene s = import_scene_file(path, uint64_t{1} << 30);
        EXPECT_TRUE(same_triangles(s.triangles, want, 1e-5f));
        EXPECT_EQ(s.triangles_in, want.size());
        EXPECT_EQ(s.counts.nodes, doc.nodes.size());
        EXPECT_EQ(s.counts.instances_expanded, 1u);  // "tri" placed twice
        EXPECT_EQ(s.counts.primitives_skipped, 2u);  // the two line segments
        EXPECT_EQ(std::count(s.caster.begin(), s.caster.end(), uint8_t{1}), static_cast<long>(want.size()));
    }
    // The check bites: a document placed differently is not the same triangles.
    GltfDocument moved = doc;
    moved.nodes[2].matrix = glm::translate(glm::mat4(1.0f), {0, 0, 2.5f});
    const auto path = test_dir() / "moved.glb";
    write_gltf(path, gltf_parts(moved), GltfContainer::glb);
    EXPECT_FALSE(same_triangles(import_scene_file(path, uint64_t{1} << 30).triangles, want, 1e-5f));
}

// glTF is Y-up: a file's +Y becomes the world's +Z unless --up says otherwise.
TEST(SceneImport, GltfUpIsTurnedIntoZUp) {
    GltfDocument d;
    d.meshes = {box_mesh("tower", {-1, 0, -1}, {1, 10, 1}, glm::vec3(0.5f))};
    d.nodes = {{"tower", glm::mat4(1.0f), 0, {}}};
    const auto path = test_dir() / "tower.glb";
    write_gltf(path, gltf_parts(d), GltfContainer::glb);
    EXPECT_EQ(default_up_axis(path), UpAxis::y);
    MeshSceneOptions o;
    o.ground = false;
    const LoadedScene up = load_scene_input(path, o);
    EXPECT_NEAR(up.bounds_max.z - up.bounds_min.z, 10.0f, 1e-5f);
    o.up = UpAxis::z;
    const LoadedScene lying = load_scene_input(path, o);
    EXPECT_NEAR(lying.bounds_max.y - lying.bounds_min.y, 10.0f, 1e-5f);
    EXPECT_NEAR(lying.bounds_max.z - lying.bounds_min.z, 2.0f, 1e-5f);
}

// Casters and receivers by node or mesh name in a scene file; a name that matches nothing fails.
TEST(SceneImport, CastersAndReceiversByName) {
    const auto dir = test_dir();
    write_gltf(dir / "h.glb", gltf_parts(hierarchy()), GltfContainer::glb);
    const auto casting = [&](const std::string& entry) {
        std::ofstream(dir / "s.json") << R"({"meshes": [{"file": "h.glb", )" << entry << R"(}], "ground": {"enabled": false}})";
        const LoadedScene s = load_scene_input(dir / "s.json", {});
        return std::count(s.geometry.caster.begin(), s.geometry.caster.end(), uint8_t{1});
    };
    EXPECT_EQ(casting(R"("up": "y")"), 14);
    EXPECT_EQ(casting(R"("receivers": ["floor"])"), 2);       // the node "floor" (its box) receives only
    EXPECT_EQ(casting(R"("receivers": ["tri"])"), 12);        // the mesh "tri", both instances
    EXPECT_EQ(casting(R"("casters": ["a"])"), 1);             // only node "a"'s instance
    EXPECT_EQ(casting(R"("casters": ["root"])"), 14);         // a subtree
    EXPECT_EQ(casting(R"("casters": ["b"], "caster": false)"), 0);
    try {
        (void)casting(R"("casters": ["sofa"])");
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("casters: no node or mesh is named 'sofa'"), std::string::npos) << e.what();
    }
}

// What assimp alone lets through quietly is refused by the scan, each in one line naming the file.
TEST(SceneImport, TheScanRefusesWhatAssimpWouldDrop) {
    const auto dir = test_dir();
    GltfParts parts = gltf_parts(hierarchy());
    // An index beyond its mesh's vertices: assimp drops the face and goes on.
    {
        GltfParts bad = parts;
        const auto& view = bad.json["bufferViews"][bad.json["accessors"][1]["bufferView"].get<std::size_t>()];
        const std::size_t at = view["byteOffset"].get<std::size_t>();
        const uint32_t index = 7;
        std::memcpy(bad.bin.data() + at, &index, 4);
        write_gltf(dir / "index.glb", bad, GltfContainer::glb);
        try {
            (void)import_scene_file(dir / "index.glb", uint64_t{1} << 30);
            ADD_FAILURE() << "no error";
        } catch (const InputError& e) {
            EXPECT_EQ(std::string(e.what()), (dir / "index.glb").string() + ": meshes[0].primitives[0]: index 7 is beyond its 3 vertices");
        }
    }
    // A required extension that changes geometry, and a hierarchy cycle.
    for (const auto& [name, edit, want] : std::vector<std::tuple<std::string, std::function<void(nlohmann::json&)>, std::string>>{
             {"draco.glb", [](nlohmann::json& j) { j["extensionsRequired"] = {"KHR_draco_mesh_compression"}; },
              "requires the extension KHR_draco_mesh_compression, which changes the geometry and is not supported"},
             {"look.glb", [](nlohmann::json& j) { j["extensionsRequired"] = {"KHR_materials_unlit"}; }, ""},
             {"cycle.glb", [](nlohmann::json& j) { j["nodes"][1]["children"] = {0}; }, "the node hierarchy has a cycle"}}) {
        GltfParts bad = parts;
        edit(bad.json);
        write_gltf(dir / name, bad, GltfContainer::glb);
        std::string got;
        try {
            (void)import_scene_file(dir / name, uint64_t{1} << 30);
        } catch (const InputError& e) {
            got = e.what();
        }
        EXPECT_EQ(got.empty(), want.empty()) << name << ": " << got;
        EXPECT_NE(got.find(want), std::string::npos) << got;
        EXPECT_EQ(got.find('\n'), std::string::npos);
    }
}

// A file's normals and colours come through with the hierarchy applied (normals by the inverse
// transpose: a non-uniform scale tilts them), and a scene file mixing formats gives every triangle
// a colour: the file's, the default albedo for a mesh file, the ground's.
TEST(SceneImport, NormalsAndColoursFromTheFile) {
    GltfDocument d;
    GltfMesh tri = one_triangle("tri");
    tri.color = {0.2f, 0.4f, 0.6f};
    const glm::vec3 n = glm::normalize(glm::vec3(1, 1, 0));
    tri.normals = {n, n, n};
    d.meshes = {tri, box_mesh("plain", {0, 0, 0}, {1, 1, 1}, glm::vec3(0.5f))};
    d.nodes = {{"root", glm::mat4(1.0f), std::nullopt, {1, 2}},
               {"stretched", glm::scale(glm::mat4(1.0f), {2, 1, 1}), 0, {}},
               {"plain", glm::translate(glm::mat4(1.0f), {5, 0, 0}), 1, {}}};
    const auto dir = test_dir();
    write_gltf(dir / "n.glb", gltf_parts(d), GltfContainer::glb);
    const ImportedScene s = import_scene_file(dir / "n.glb", uint64_t{1} << 30);
    ASSERT_EQ(s.triangles.size(), 13u);
    ASSERT_EQ(s.corner_normals.size(), 39u);
    ASSERT_EQ(s.base_color.size(), 13u);
    // x scaled by 2: the normal (1, 1, 0) becomes (1/2, 1, 0), normalized.
    const glm::vec3 want = glm::normalize(glm::vec3(0.5f, 1.0f, 0.0f));
    std::size_t tri_at = s.triangles[0][0].x < 4.0f ? 0 : 12;
    for (int k = 0; k < 3; ++k) EXPECT_LT(glm::length(s.corner_normals[3 * tri_at + static_cast<std::size_t>(k)] - want), 1e-6f);
    EXPECT_LT(glm::length(s.base_color[tri_at] - glm::vec3(0.2f, 0.4f, 0.6f)), 1e-6f);
    const std::size_t box_at = tri_at == 0 ? 1 : 0;
    EXPECT_EQ(s.corner_normals[3 * box_at], glm::vec3(0.0f)) << "no NORMAL attribute: computed later";
    EXPECT_LT(glm::length(s.base_color[box_at] - glm::vec3(0.5f)), 1e-6f);

    std::filesystem::copy_file(std::filesystem::path(GRIDSHADOW_SOURCE_DIR) / "meshes/cube.obj", dir / "cube.obj",
                               std::filesystem::copy_options::overwrite_existing);
    std::ofstream(dir / "mixed.json") << R"({"meshes": [{"file": "cube.obj"}, {"file": "n.glb"}]})";
    const LoadedScene mixed = load_scene_input(dir / "mixed.json", {});
    const SceneGeometry& g = mixed.geometry;
    ASSERT_EQ(g.triangles.size(), 12u + 13u + 2u);
    ASSERT_EQ(g.base_color.size(), g.triangles.size());
    ASSERT_EQ(g.corner_normals.size(), 3 * g.triangles.size());
    EXPECT_EQ(g.base_color[0], kDefaultAlbedo);                    // the OBJ's
    EXPECT_EQ(g.base_color[g.triangles.size() - 1], kGroundAlbedo);  // the ground's
    std::size_t file_coloured = 0;
    for (std::size_t i = 12; i < 25; ++i) file_coloured += glm::length(g.base_color[i] - glm::vec3(0.2f, 0.4f, 0.6f)) < 1e-6f;
    EXPECT_EQ(file_coloured, 1u);
    // Without any scene format there is no shading data at all.
    std::ofstream(dir / "plain.json") << R"({"meshes": [{"file": "cube.obj"}]})";
    EXPECT_TRUE(load_scene_input(dir / "plain.json", {}).geometry.base_color.empty());
}

}  // namespace
}  // namespace gridshadow
