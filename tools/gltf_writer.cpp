#include "gltf_writer.hpp"

#include <cstring>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>
#include <glm/gtc/type_ptr.hpp>

namespace gridshadow {
namespace {

void pad4(std::vector<uint8_t>& b, uint8_t with) {
    while (b.size() % 4) b.push_back(with);
}

template <class T>
std::size_t append(std::vector<uint8_t>& bin, const std::vector<T>& values) {
    pad4(bin, 0);
    const std::size_t offset = bin.size();
    bin.resize(offset + values.size() * sizeof(T));
    std::memcpy(bin.data() + offset, values.data(), values.size() * sizeof(T));
    return offset;
}

std::string base64(const std::vector<uint8_t>& b) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < b.size(); i += 3) {
        const uint32_t v = (uint32_t{b[i]} << 16) | (i + 1 < b.size() ? uint32_t{b[i + 1]} << 8 : 0) |
                           (i + 2 < b.size() ? uint32_t{b[i + 2]} : 0);
        out += k[(v >> 18) & 63];
        out += k[(v >> 12) & 63];
        out += i + 1 < b.size() ? k[(v >> 6) & 63] : '=';
        out += i + 2 < b.size() ? k[v & 63] : '=';
    }
    return out;
}

void write_bytes(const std::filesystem::path& path, const void* data, std::size_t size) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write", path.string()));
}

}  // namespace

GltfParts gltf_parts(const GltfDocument& doc) {
    using json = nlohmann::json;
    GltfParts p;
    json meshes = json::array(), accessors = json::array(), views = json::array(), materials = json::array();
    for (const GltfMesh& m : doc.meshes) {
        glm::vec3 lo(INFINITY), hi(-INFINITY);
        for (const glm::vec3& v : m.positions) {
            lo = glm::min(lo, v);
            hi = glm::max(hi, v);
        }
        std::vector<float> xyz;
        for (const glm::vec3& v : m.positions) xyz.insert(xyz.end(), {v.x, v.y, v.z});
        const std::size_t pos_at = append(p.bin, xyz);
        views.push_back({{"buffer", 0}, {"byteOffset", pos_at}, {"byteLength", xyz.size() * 4}, {"target", 34962}});
        accessors.push_back({{"bufferView", views.size() - 1}, {"componentType", 5126}, {"count", m.positions.size()},
                             {"type", "VEC3"}, {"min", {lo.x, lo.y, lo.z}}, {"max", {hi.x, hi.y, hi.z}}});
        json prim = {{"attributes", {{"POSITION", accessors.size() - 1}}}, {"mode", m.mode}, {"material", materials.size()}};
        if (!m.normals.empty()) {
            std::vector<float> n;
            for (const glm::vec3& v : m.normals) n.insert(n.end(), {v.x, v.y, v.z});
            const std::size_t at = append(p.bin, n);
            views.push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", n.size() * 4}, {"target", 34962}});
            accessors.push_back({{"bufferView", views.size() - 1}, {"componentType", 5126}, {"count", m.normals.size()}, {"type", "VEC3"}});
            prim["attributes"]["NORMAL"] = accessors.size() - 1;
        }
        if (!m.indices.empty()) {
            const std::size_t idx_at = append(p.bin, m.indices);
            views.push_back({{"buffer", 0}, {"byteOffset", idx_at}, {"byteLength", m.indices.size() * 4}, {"target", 34963}});
            accessors.push_back({{"bufferView", views.size() - 1}, {"componentType", 5125}, {"count", m.indices.size()},
                                 {"type", "SCALAR"}});
            prim["indices"] = accessors.size() - 1;
        }
        materials.push_back({{"name", m.name}, {"pbrMetallicRoughness", {{"baseColorFactor", {m.color.r, m.color.g, m.color.b, 1.0f}}}}});
        meshes.push_back({{"name", m.name}, {"primitives", json::array({prim})}});
    }
    pad4(p.bin, 0);
    json nodes = json::array();
    std::vector<bool> child(doc.nodes.size(), false);
    for (const GltfNode& n : doc.nodes) {
        json j = {{"name", n.name}};
        if (n.matrix != glm::mat4(1.0f)) {
            const float* m = glm::value_ptr(n.matrix);  // column-major, as glTF's matrix
            j["matrix"] = std::vector<float>(m, m + 16);
        }
        if (n.mesh) j["mesh"] = *n.mesh;
        if (!n.children.empty()) j["children"] = n.children;
        for (std::size_t c : n.children)
            if (c < child.size()) child[c] = true;
        nodes.push_back(j);
    }
    std::vector<std::size_t> roots = doc.roots;
    if (roots.empty())
        for (std::size_t i = 0; i < doc.nodes.size(); ++i)
            if (!child[i]) roots.push_back(i);
    p.json = {{"asset", {{"version", "2.0"}, {"generator", "gridshadow"}}},
              {"scene", 0},
              {"scenes", json::array({{{"nodes", roots}}})},
              {"nodes", nodes},
              {"meshes", meshes},
              {"materials", materials},
              {"accessors", accessors},
              {"bufferViews", views},
              {"buffers", json::array({{{"byteLength", p.bin.size()}}})}};
    return p;
}

void write_gltf(const std::filesystem::path& path, const GltfParts& parts, GltfContainer container) {
    nlohmann::json j = parts.json;
    if (container == GltfContainer::glb) {
        std::string text = j.dump();
        while (text.size() % 4) text += ' ';
        std::vector<uint8_t> out(12);
        const auto put = [&](uint32_t v) {
            const std::size_t at = out.size();
            out.resize(at + 4);
            std::memcpy(out.data() + at, &v, 4);
        };
        put(static_cast<uint32_t>(text.size()));
        put(0x4E4F534A);
        out.insert(out.end(), text.begin(), text.end());
        put(static_cast<uint32_t>(parts.bin.size()));
        put(0x004E4942);
        out.insert(out.end(), parts.bin.begin(), parts.bin.end());
        const uint32_t header[3] = {0x46546C67, 2, static_cast<uint32_t>(out.size())};
        std::memcpy(out.data(), header, 12);
        write_bytes(path, out.data(), out.size());
        return;
    }
    if (container == GltfContainer::embedded) {
        j["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(parts.bin);
    } else {
        const std::filesystem::path bin = std::filesystem::path(path).replace_extension(".bin");
        j["buffers"][0]["uri"] = bin.filename().string();
        write_bytes(bin, parts.bin.data(), parts.bin.size());
    }
    const std::string text = j.dump(1);
    write_bytes(path, text.data(), text.size());
}

GltfMesh box_mesh(const std::string& name, glm::vec3 lo, glm::vec3 hi, glm::vec3 color) {
    GltfMesh m;
    m.name = name;
    m.color = color;
    for (int i = 0; i < 8; ++i)
        m.positions.push_back({i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
    // Two counter-clockwise triangles per face seen from outside.
    m.indices = {0, 2, 1, 1, 2, 3,  4, 5, 6, 5, 7, 6,  0, 1, 4, 1, 5, 4,
                 2, 6, 3, 3, 6, 7,  0, 4, 2, 2, 4, 6,  1, 3, 5, 3, 7, 5};
    return m;
}

}  // namespace gridshadow
