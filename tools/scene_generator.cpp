// gridshadow-scenes: writes the multi-object glTF scenes of the bench and the tests, made from
// generated primitives (no third-party assets): a city block of instanced buildings on a ground,
// a room of furniture (instanced chairs, a table whose legs are child nodes, a lines primitive
// that casts nothing), a bumpy closed rock of small triangles (a scanned object), and a field of instanced spheres of about N triangles in many nodes. Any
// other extension than .glb/.gltf is the same scene converted by assimp's exporter (COLLADA, FBX,
// OBJ, PLY, STL, ...), for comparing the formats' loads.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>

#include "cli_error.hpp"
#include "cli_parse.hpp"
#include "gltf_writer.hpp"

using namespace gridshadow;

namespace {

// A deterministic generator (the same bytes on every platform, unlike <random>'s distributions).
struct Lcg {
    uint64_t s;
    float next() {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        return static_cast<float>(s >> 40) / static_cast<float>(1ull << 24);
    }
};

std::size_t add_node(GltfDocument& d, std::string name, glm::mat4 m, std::optional<std::size_t> mesh = {}) {
    d.nodes.push_back({std::move(name), m, mesh, {}});
    return d.nodes.size() - 1;
}

// A new node under `parent` (its index taken first: adding a node may move every node).
std::size_t add_child(GltfDocument& d, std::size_t parent, std::string name, glm::mat4 m,
                      std::optional<std::size_t> mesh = {}) {
    const std::size_t n = add_node(d, std::move(name), m, mesh);
    d.nodes[parent].children.push_back(n);
    return n;
}

// glTF is Y-up: the scenes stand on the XZ plane, up along +Y.
GltfDocument city_block() {
    GltfDocument d;
    d.meshes.push_back(box_mesh("ground", {-60, -1, -60}, {60, 0, 60}, {0.45f, 0.45f, 0.42f}));
    const std::array<glm::vec3, 3> colors{{{0.75f, 0.7f, 0.6f}, {0.6f, 0.65f, 0.75f}, {0.8f, 0.55f, 0.45f}}};
    for (int k = 0; k < 3; ++k)  // three building shapes, each instanced many times
        d.meshes.push_back(box_mesh(fmt::format("building_{}", k), {-0.5f, 0, -0.5f}, {0.5f, 1, 0.5f}, colors[k]));
    // A rooftop water tank: a 16-sided cylinder, instanced on some roofs.
    GltfMesh tank;
    tank.name = "tank";
    tank.color = {0.5f, 0.35f, 0.25f};
    for (int i = 0; i < 16; ++i) {
        const float a = 6.2831853f * static_cast<float>(i) / 16.0f;
        tank.positions.push_back({0.5f * std::cos(a), 0.0f, 0.5f * std::sin(a)});
        tank.positions.push_back({0.5f * std::cos(a), 1.0f, 0.5f * std::sin(a)});
    }
    tank.positions.push_back({0, 1, 0});
    for (uint32_t i = 0; i < 16; ++i) {
        const uint32_t a = 2 * i, b = 2 * ((i + 1) % 16);
        tank.indices.insert(tank.indices.end(), {a, a + 1, b, b, a + 1, b + 1, a + 1, 32, b + 1});
    }
    d.meshes.push_back(tank);
    const std::size_t root = add_node(d, "city", glm::mat4(1.0f));
    add_child(d, root, "ground", glm::mat4(1.0f), 0);
    Lcg rng{17};
    for (int bx = 0; bx < 3; ++bx)
        for (int bz = 0; bz < 3; ++bz) {
            const std::size_t block = add_child(d, root, fmt::format("block_{}_{}", bx, bz),
                                                glm::translate(glm::mat4(1.0f), {-36.0f + 36.0f * bx, 0, -36.0f + 36.0f * bz}));
            for (int i = 0; i < 4; ++i)
                for (int j = 0; j < 4; ++j) {
                    const float w = 4.0f + 2.0f * rng.next(), h = 6.0f + 30.0f * rng.next() * rng.next();
                    const glm::mat4 m = glm::scale(glm::translate(glm::mat4(1.0f), {-10.5f + 7.0f * i, 0, -10.5f + 7.0f * j}),
                                                   {w, h, w});
                    const std::size_t kind = 1 + static_cast<std::size_t>(3.0f * rng.next()) % 3;
                    const std::size_t b = add_child(d, block, fmt::format("building_{}_{}_{}_{}", bx, bz, i, j), m, kind);
                    if (rng.next() < 0.4f)  // a tank on the roof, in the building's frame
                        add_child(d, b, fmt::format("tank_{}_{}_{}_{}", bx, bz, i, j),
                                  glm::scale(glm::translate(glm::mat4(1.0f), {0.1f, 1.0f, 0.1f}), {0.25f, 0.12f, 0.25f}), 4);
                }
        }
    return d;
}

GltfDocument room() {
    GltfDocument d;
    d.meshes.push_back(box_mesh("floor", {-5, -0.1f, -4}, {5, 0, 4}, {0.55f, 0.4f, 0.3f}));
    d.meshes.push_back(box_mesh("wall", {-5, 0, -4.1f}, {5, 3, -4}, {0.85f, 0.85f, 0.8f}));
    d.meshes.push_back(box_mesh("table_top", {-1.2f, 0.72f, -0.7f}, {1.2f, 0.78f, 0.7f}, {0.5f, 0.3f, 0.15f}));
    d.meshes.push_back(box_mesh("leg", {-0.04f, 0, -0.04f}, {0.04f, 0.72f, 0.04f}, {0.4f, 0.25f, 0.1f}));
    // A chair: seat, back and four legs in one mesh.
    GltfMesh chair = box_mesh("chair", {-0.22f, 0.42f, -0.22f}, {0.22f, 0.46f, 0.22f}, {0.3f, 0.3f, 0.35f});
    const auto add_box = [&](glm::vec3 lo, glm::vec3 hi) {
        const GltfMesh b = box_mesh("", lo, hi, {});
        const auto base = static_cast<uint32_t>(chair.positions.size());
        chair.positions.insert(chair.positions.end(), b.positions.begin(), b.positions.end());
        for (uint32_t i : b.indices) chair.indices.push_back(base + i);
    };
    add_box({-0.22f, 0.46f, 0.18f}, {0.22f, 0.95f, 0.22f});
    for (float x : {-0.2f, 0.17f})
        for (float z : {-0.2f, 0.17f}) add_box({x, 0, z}, {x + 0.03f, 0.42f, z + 0.03f});
    d.meshes.push_back(chair);
    d.meshes.push_back(box_mesh("shelf", {-0.6f, 0, -0.18f}, {0.6f, 1.8f, 0.18f}, {0.45f, 0.3f, 0.2f}));
    // A guide line on the floor: a lines primitive, which casts and receives nothing.
    GltfMesh guide;
    guide.name = "guide";
    guide.mode = 1;
    guide.positions = {{-4, 0.01f, 3}, {4, 0.01f, 3}, {4, 0.01f, -3}};
    guide.indices = {0, 1, 1, 2};
    d.meshes.push_back(guide);
    const std::size_t root = add_node(d, "room", glm::mat4(1.0f));
    const auto child = [&](std::size_t parent, std::string name, glm::mat4 m, std::optional<std::size_t> mesh) {
        return add_child(d, parent, std::move(name), m, mesh);
    };
    child(root, "floor", glm::mat4(1.0f), 0);
    child(root, "back_wall", glm::mat4(1.0f), 1);
    // The side wall: the back wall shortened, turned a quarter about +Y (z -> x), moved to the left edge.
    child(root, "side_wall",
          glm::translate(glm::mat4(1.0f), {-1.0f, 0, 0}) * glm::rotate(glm::mat4(1.0f), glm::radians(90.0f), {0, 1, 0}) *
              glm::scale(glm::mat4(1.0f), {0.8f, 1, 1}),
          1);
    const std::size_t table = child(root, "table", glm::translate(glm::mat4(1.0f), {0.5f, 0, 0.5f}), 2);
    for (float x : {-1.1f, 1.1f})
        for (float z : {-0.6f, 0.6f}) child(table, fmt::format("leg_{}_{}", x, z), glm::translate(glm::mat4(1.0f), {x, 0, z}), 3);
    int k = 0;
    for (const auto& [pos, turn] : std::vector<std::pair<glm::vec3, float>>{
             {{0.5f, 0, -0.5f}, 0.0f}, {{0.5f, 0, 1.5f}, 180.0f}, {{-1.2f, 0, 0.5f}, 90.0f}, {{2.2f, 0, 0.5f}, -90.0f}})
        child(root, fmt::format("chair_{}", k++),
              glm::rotate(glm::translate(glm::mat4(1.0f), pos), glm::radians(turn), {0, 1, 0}), 4);
    child(root, "shelf", glm::translate(glm::mat4(1.0f), {3.5f, 0, -3.7f}), 5);
    child(root, "guide", glm::mat4(1.0f), 6);
    return d;
}

// A closed bumpy sphere of 3,696 triangles, radius about 1, resting 0.2 above the ground plane
// y = 0: a scanned object's small triangles, concave creases and shadows on itself. Radii from a
// sum of sines and a hashed jitter (integers), so the bytes are the same on every platform.
GltfDocument rock() {
    GltfDocument d;
    GltfMesh m;
    m.name = "rock";
    m.color = {0.6f, 0.55f, 0.5f};
    const int slices = 44, stacks = 43;
    for (int i = 1; i < stacks; ++i) {
        const double ph = 3.14159265358979 * i / stacks;
        for (int j = 0; j < slices; ++j) {
            const double th = 2.0 * 3.14159265358979 * j / slices;
            const double bumps = 0.12 * std::sin(3 * th + 0.3) * std::cos(2 * ph + 0.15) +
                                 0.06 * std::sin(7 * th + 1.1) * std::cos(5 * ph + 0.55) +
                                 0.03 * std::sin(13 * th + 2.3) * std::cos(11 * ph + 1.15) +
                                 0.015 * std::sin(29 * th + 0.7) * std::cos(23 * ph + 0.35);
            const uint32_t h = (static_cast<uint32_t>(i) * 73856093u) ^ (static_cast<uint32_t>(j) * 19349663u);
            const double r = 1.0 + bumps + 0.02 * ((h % 1000u) / 1000.0 - 0.5);
            m.positions.emplace_back(r * std::sin(ph) * std::cos(th), r * std::cos(ph) + 1.2, r * std::sin(ph) * std::sin(th));
        }
    }
    const auto top = static_cast<uint32_t>(m.positions.size()), bottom = top + 1;
    m.positions.emplace_back(0.0f, 2.2f, 0.0f);
    m.positions.emplace_back(0.0f, 0.2f, 0.0f);
    const auto at = [&](int i, int j) { return static_cast<uint32_t>(i * slices + (j % slices)); };
    for (int i = 0; i < stacks - 2; ++i)
        for (int j = 0; j < slices; ++j)
            m.indices.insert(m.indices.end(), {at(i, j), at(i, j + 1), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j)});
    for (int j = 0; j < slices; ++j) {
        m.indices.insert(m.indices.end(), {top, at(0, j + 1), at(0, j)});
        m.indices.insert(m.indices.end(), {bottom, at(stacks - 2, j), at(stacks - 2, j + 1)});
    }
    d.meshes.push_back(m);
    add_node(d, "rock", glm::mat4(1.0f), 0);
    return d;
}

// About `triangles` triangles: a ground and UV spheres (440 triangles each) in a grid of nodes,
// grouped in rows: one mesh instanced by every node, or (`unique`) a mesh of its own per node,
// so that the file holds every triangle.
GltfDocument spheres(std::size_t triangles, bool unique) {
    GltfDocument d;
    GltfMesh s;
    s.name = "sphere";
    s.color = {0.7f, 0.3f, 0.3f};
    // Rings 1 .. rings-1 of vertices and a vertex at each pole: no degenerate triangle.
    const int rings = 12, segments = 20;
    s.positions.push_back({0, 1, 0});
    for (int r = 1; r < rings; ++r)
        for (int g = 0; g < segments; ++g) {
            const float th = 3.14159265f * r / rings, ph = 6.2831853f * g / segments;
            s.positions.push_back({std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)});
        }
    s.positions.push_back({0, -1, 0});
    const auto at = [&](int r, int g) { return static_cast<uint32_t>(1 + (r - 1) * segments + g % segments); };
    const auto bottom = static_cast<uint32_t>(s.positions.size() - 1);
    for (int g = 0; g < segments; ++g) {
        s.indices.insert(s.indices.end(), {0, at(1, g + 1), at(1, g)});
        s.indices.insert(s.indices.end(), {bottom, at(rings - 1, g), at(rings - 1, g + 1)});
        for (int r = 1; r + 1 < rings; ++r)
            s.indices.insert(s.indices.end(), {at(r, g), at(r, g + 1), at(r + 1, g), at(r, g + 1), at(r + 1, g + 1), at(r + 1, g)});
    }
    d.meshes.push_back(s);
    const std::size_t per = s.indices.size() / 3;
    const auto count = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(std::max<std::size_t>(triangles / per, 1)))));
    d.meshes.push_back(box_mesh("ground", {-1.5f, -1.1f, -1.5f}, {3.0f * count, -1.0f, 3.0f * count}, {0.5f, 0.5f, 0.5f}));
    const std::size_t root = add_node(d, "field", glm::mat4(1.0f));
    add_child(d, root, "ground", glm::mat4(1.0f), 1);
    Lcg rng{5};
    for (int i = 0; i < count; ++i) {
        const std::size_t row = add_child(d, root, fmt::format("row_{}", i), glm::translate(glm::mat4(1.0f), {3.0f * i, 0, 0}));
        for (int j = 0; j < count; ++j) {
            const float lift = 1.5f * rng.next();
            std::size_t mesh = 0;
            if (unique) {
                d.meshes.push_back(d.meshes[0]);
                d.meshes.back().name = fmt::format("sphere_{}_{}", i, j);
                mesh = d.meshes.size() - 1;
            }
            add_child(d, row, fmt::format("sphere_{}_{}", i, j), glm::translate(glm::mat4(1.0f), {0, lift, 3.0f * j}), mesh);
        }
    }
    return d;
}

// Writes `doc` in the format of `output`'s extension through assimp: read from a temporary .glb,
// exported with the exporter whose extension matches.
void export_with_assimp(const GltfDocument& doc, const std::filesystem::path& output) {
    const std::filesystem::path glb = std::filesystem::path(output).concat(".tmp.glb");
    write_gltf(glb, gltf_parts(doc), GltfContainer::glb);
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(glb.string(), 0);
    std::filesystem::remove(glb);
    if (!scene) throw InputError(fmt::format("{}: assimp could not read the scene back: {}", output.string(), importer.GetErrorString()));
    const std::string ext = output.extension().string().substr(output.extension().empty() ? 0 : 1);
    Assimp::Exporter exporter;
    for (std::size_t i = 0; i < exporter.GetExportFormatCount(); ++i) {
        const aiExportFormatDesc* f = exporter.GetExportFormatDescription(i);
        if (ext != f->fileExtension) continue;
        if (exporter.Export(scene, f->id, output.string()) != AI_SUCCESS)
            throw InputError(fmt::format("{}: assimp could not export {}: {}", output.string(), f->id, exporter.GetErrorString()));
        return;
    }
    throw InputError(fmt::format("{}: no assimp exporter writes .{}", output.string(), ext));
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Writes gridshadow's generated multi-object glTF scenes."};
    std::string scene, output, container = "external";
    std::size_t triangles = 1000000;
    app.add_option("SCENE", scene, "city_block, room, rock or spheres")
        ->required()
        ->check(CLI::IsMember({"city_block", "room", "rock", "spheres"}));
    app.add_option("-o,--output", output, "Output .glb or .gltf (another extension: converted by assimp, e.g. .dae .fbx .obj)")->required();
    app.add_option("--container", container, ".gltf: its buffer embedded (a data URI) or external (NAME.bin beside it)")
        ->capture_default_str()
        ->check(CLI::IsMember({"embedded", "external"}));
    app.add_option("--triangles", triangles, "spheres: about this many triangles")->capture_default_str();
    bool unique = false;
    app.add_flag("--unique", unique, "spheres: a mesh per sphere instead of one instanced mesh");
    if (const auto status = parse_command_line(app, argc, argv)) return *status;
    return report_errors(output, [&]() -> int {
        const GltfDocument doc = scene == "city_block" ? city_block()
                                 : scene == "room"     ? room()
                                 : scene == "rock"     ? rock()
                                                       : spheres(triangles, unique);
        const std::string ext = std::filesystem::path(output).extension().string();
        if (ext == ".glb") write_gltf(output, gltf_parts(doc), GltfContainer::glb);
        else if (ext == ".gltf")
            write_gltf(output, gltf_parts(doc), container == "embedded" ? GltfContainer::embedded : GltfContainer::external);
        else export_with_assimp(doc, output);
        std::size_t placed = 0;
        for (const GltfNode& n : doc.nodes)
            if (n.mesh && doc.meshes[*n.mesh].mode == 4) placed += doc.meshes[*n.mesh].indices.size() / 3;
        std::cout << fmt::format("{}: {} nodes, {} meshes, {} triangles placed\n", output, doc.nodes.size(),
                                 doc.meshes.size(), placed);
        return 0;
    });
}
