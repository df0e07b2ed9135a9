#include "scene.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "degenerate.hpp"
#include "error.hpp"
#include "mesh_loader.hpp"

namespace gridshadow {
namespace {

using nlohmann::json;

bool within_coordinate_limit(const glm::vec3& v) {
    return std::abs(v.x) <= kMaxCoordinate && std::abs(v.y) <= kMaxCoordinate &&
           std::abs(v.z) <= kMaxCoordinate;
}

glm::dmat4 up_transform(UpAxis up) {
    // Y-up files turn about +X by 90 degrees so that their +Y becomes the world's +Z.
    if (up == UpAxis::y) return glm::rotate(glm::dmat4(1.0), glm::radians(90.0), glm::dvec3(1, 0, 0));
    return glm::dmat4(1.0);
}

class SceneParser {
public:
    explicit SceneParser(std::string file) : file_(std::move(file)) {}

    [[noreturn]] void fail(const std::string& where, const std::string& why) const {
        throw InputError(fmt::format("{}: {}{}{}", file_, where, where.empty() ? "" : ": ", why));
    }

    void only_keys(const json& obj, const std::string& where,
                   std::initializer_list<const char*> allowed) const {
        if (!obj.is_object()) fail(where, "expected an object");
        for (const auto& item : obj.items()) {
            const std::string& key = item.key();  // not a structured binding: clang 14 cannot capture one
            if (std::find_if(allowed.begin(), allowed.end(),
                             [&](const char* a) { return key == a; }) == allowed.end()) {
                std::string list;
                for (const char* a : allowed) list += fmt::format("{}'{}'", list.empty() ? "" : ", ", a);
                fail(where, fmt::format("unknown key '{}' (allowed: {})", key, list));
            }
        }
    }

    double number(const json& v, const std::string& where) const {
        if (!v.is_number()) fail(where, "expected a number");
        const double d = v.get<double>();
        if (!std::isfinite(d)) fail(where, "not a finite number");
        return d;
    }

    glm::dvec3 vec3(const json& v, const std::string& where) const {
        if (!v.is_array() || v.size() != 3) fail(where, "expected an array of 3 numbers");
        return {number(v[0], where), number(v[1], where), number(v[2], where)};
    }

    bool boolean(const json& v, const std::string& where) const {
        if (!v.is_boolean()) fail(where, "expected true or false");
        return v.get<bool>();
    }

    SceneMeshSpec mesh(const json& m, const std::string& where,
                       const std::filesystem::path& dir) const {
        only_keys(m, where, {"file", "up", "scale", "rotate", "translate", "caster", "casters", "receivers"});
        if (!m.contains("file") || !m["file"].is_string()) fail(where, "needs \"file\": a path");
        SceneMeshSpec spec;
        const std::filesystem::path file = m["file"].get<std::string>();
        spec.file = file.is_absolute() ? file : dir / file;
        UpAxis up = default_up_axis(spec.file);
        if (m.contains("up")) {
            if (!m["up"].is_string()) fail(where + ".up", "expected \"y\" or \"z\"");
            const std::string u = m["up"].get<std::string>();
            if (u != "y" && u != "z") fail(where + ".up", fmt::format("'{}' is not \"y\" or \"z\"", u));
            up = u == "y" ? UpAxis::y : UpAxis::z;
        }
        glm::dvec3 scale(1.0), rotate(0.0), translate(0.0);
        if (m.contains("scale")) {
            scale = m["scale"].is_number() ? glm::dvec3(number(m["scale"], where + ".scale"))
                                           : vec3(m["scale"], where + ".scale");
            for (int a = 0; a < 3; ++a)
                if (scale[a] == 0.0) fail(where + ".scale", "a zero scale flattens the mesh");
        }
        if (m.contains("rotate")) rotate = vec3(m["rotate"], where + ".rotate");
        if (m.contains("translate")) translate = vec3(m["translate"], where + ".translate");
        if (m.contains("caster")) spec.caster = boolean(m["caster"], where + ".caster");
        for (const char* key : {"casters", "receivers"}) {
            if (!m.contains(key)) continue;
            if (!is_assimp_path(spec.file))
                fail(where + "." + key, "names nodes and meshes of a scene format (glTF, FBX, COLLADA, ...), not of this file");
            if (!m[key].is_array()) fail(where + "." + key, "expected an array of node or mesh names");
            std::vector<std::string>& list = std::string(key) == "casters" ? spec.names.casters : spec.names.receivers;
            for (const json& n : m[key]) {
                if (!n.is_string()) fail(where + "." + key, "expected an array of node or mesh names");
                list.push_back(n.get<std::string>());
            }
        }
        if (!spec.names.casters.empty() && !spec.names.receivers.empty())
            fail(where, "give \"casters\" or \"receivers\", not both");
        // world_from_mesh = T * Rz * Ry * Rx * S * Up: scale in file axes, then Euler degrees.
        glm::dmat4 w = glm::translate(glm::dmat4(1.0), translate);
        w = glm::rotate(w, glm::radians(rotate.z), glm::dvec3(0, 0, 1));
        w = glm::rotate(w, glm::radians(rotate.y), glm::dvec3(0, 1, 0));
        w = glm::rotate(w, glm::radians(rotate.x), glm::dvec3(1, 0, 0));
        w = glm::scale(w, scale);
        spec.world_from_mesh = w * up_transform(up);
        return spec;
    }

    GroundSpec ground(const json& g) const {
        GroundSpec spec;
        if (g.is_boolean()) {
            spec.enabled = g.get<bool>();
            return spec;
        }
        only_keys(g, "ground", {"enabled", "size", "height", "caster"});
        if (g.contains("enabled")) spec.enabled = boolean(g["enabled"], "ground.enabled");
        if (g.contains("size")) {
            spec.size = static_cast<float>(number(g["size"], "ground.size"));
            if (!(spec.size > 0.0f)) fail("ground.size", "must be positive");
        }
        if (g.contains("height")) spec.height = static_cast<float>(number(g["height"], "ground.height"));
        if (g.contains("caster")) spec.caster = boolean(g["caster"], "ground.caster");
        return spec;
    }

private:
    std::string file_;
};

}  // namespace

std::optional<UpAxis> parse_up_axis(const std::string& s) {
    if (s == "y" || s == "Y") return UpAxis::y;
    if (s == "z" || s == "Z") return UpAxis::z;
    if (s == "auto") return std::nullopt;
    throw InputError(fmt::format("--up: '{}' is not y, z or auto", s));
}

UpAxis default_up_axis(const std::filesystem::path& file) { return is_assimp_path(file) ? UpAxis::y : UpAxis::z; }

SceneSpec parse_scene_file(const std::filesystem::path& path) {
    const std::string name = path.string();
    std::ifstream in(path);
    if (!in) throw InputError(fmt::format("{}: cannot open", name));
    json doc;
    try {
        doc = json::parse(in);
    } catch (const json::parse_error& e) {
        throw InputError(fmt::format("{}: not valid JSON (byte {}): {}", name, e.byte,
                                     std::string(e.what()).substr(std::string(e.what()).rfind(':') + 2)));
    } catch (const json::out_of_range& e) {  // a number beyond double
        throw InputError(fmt::format("{}: not valid JSON: {}", name,
                                     std::string(e.what()).substr(std::string(e.what()).find(']') + 2)));
    }
    SceneParser p(name);
    p.only_keys(doc, "", {"meshes", "ground"});
    if (!doc.contains("meshes") || !doc["meshes"].is_array() || doc["meshes"].empty())
        p.fail("", "needs \"meshes\": a non-empty array");
    SceneSpec spec;
    spec.source = name;
    const auto dir = path.parent_path();
    for (std::size_t i = 0; i < doc["meshes"].size(); ++i)
        spec.meshes.push_back(p.mesh(doc["meshes"][i], fmt::format("meshes[{}]", i), dir));
    if (doc.contains("ground")) spec.ground = p.ground(doc["ground"]);
    return spec;
}

LoadedScene load_scene(const SceneSpec& spec) {
    LoadedScene scene;
    auto& geo = scene.geometry;
    for (std::size_t i = 0; i < spec.meshes.size(); ++i) {
        const SceneMeshSpec& m = spec.meshes[i];
        LoadedMesh mesh;
        std::vector<uint8_t> casts;  // per triangle, from the file's names; empty: all m.caster
        std::vector<glm::vec3> normals, colors;  // a scene format's shading; empty for a mesh file
        // What the meshes loaded so far keep (triangles and flags) is no longer available.
        const std::uint64_t kept = geo.triangles.size() * (sizeof(Triangle) + 1);
        const std::uint64_t left = spec.max_memory_bytes > kept ? spec.max_memory_bytes - kept : 0;
        try {
            if (is_assimp_path(m.file)) {
                const auto part = [&, i](double f) {
                    if (spec.progress) spec.progress((static_cast<double>(i) + f) / static_cast<double>(spec.meshes.size()));
                };
                ImportedScene imported = import_scene_file(m.file, left, m.names, part);
                mesh.triangles = std::move(imported.triangles);
                mesh.triangles_in = imported.triangles_in;
                mesh.degenerate_removed = imported.degenerate_removed;
                casts = std::move(imported.caster);
                normals = std::move(imported.corner_normals);
                colors = std::move(imported.base_color);
                scene.imported = true;
                scene.counts.meshes += imported.counts.meshes;
                scene.counts.nodes += imported.counts.nodes;
                scene.counts.instances_expanded += imported.counts.instances_expanded;
                scene.counts.primitives_skipped += imported.counts.primitives_skipped;
            } else {
                mesh = load_mesh(m.file, left);
            }
        } catch (const InputError& e) {
            if (spec.source.empty()) throw;
            throw InputError(fmt::format("{}: meshes[{}]: {}", spec.source, i, e.what()));
        }
        scene.triangles_in += mesh.triangles_in;
        scene.degenerate_removed += mesh.degenerate_removed;
        if (casts.empty()) casts.assign(mesh.triangles.size(), 1);
        for (Triangle& t : mesh.triangles)
            for (glm::vec3& v : t) {
                const glm::dvec4 w = m.world_from_mesh * glm::dvec4(glm::dvec3(v), 1.0);
                v = glm::vec3(w);
            }
        const glm::dmat3 normal_world = glm::transpose(glm::inverse(glm::dmat3(m.world_from_mesh)));
        for (glm::vec3& n : normals)
            if (n != glm::vec3(0.0f)) n = glm::vec3(glm::normalize(normal_world * glm::dvec3(n)));
        // Rounding to float in world space can collapse a thin triangle: count it too (its
        // caster flag goes with it).
        std::size_t out = 0;
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
            if (is_exactly_degenerate(mesh.triangles[t])) continue;
            mesh.triangles[out] = mesh.triangles[t];
            if (!colors.empty()) {
                colors[out] = colors[t];
                for (std::size_t c = 0; c < 3; ++c) normals[3 * out + c] = normals[3 * t + c];
            }
            casts[out++] = casts[t];
        }
        scene.degenerate_removed += mesh.triangles.size() - out;
        mesh.triangles.resize(out);
        casts.resize(out);
        if (!colors.empty()) {
            colors.resize(out);
            normals.resize(3 * out);
        }
        for (const Triangle& t : mesh.triangles)
            for (const glm::vec3& v : t) {
                // Named as the loader names a mesh of this scene: "scene.json: meshes[i]: file".
                const auto where = [&] {
                    return spec.source.empty()
                               ? m.file.string()
                               : fmt::format("{}: meshes[{}]: {}", spec.source, i, m.file.string());
                };
                if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
                    throw InputError(fmt::format("{}: transform overflows float", where()));
                if (!within_coordinate_limit(v))
                    throw InputError(fmt::format(
                        "{}: vertex ({}, {}, {}) lies beyond +-2^60 (about 1.15e18){}: the exact "
                        "grid and the shader need coordinates whose products stay finite in float",
                        where(), v.x, v.y, v.z, spec.source.empty() ? "" : " in world space"));
            }
        geo.triangles.insert(geo.triangles.end(), mesh.triangles.begin(), mesh.triangles.end());
        for (const uint8_t c : casts) geo.caster.push_back(m.caster && c ? 1 : 0);
        // Shading data: once any file brings it, every triangle has it (the others the default
        // albedo and computed normals).
        if (!colors.empty() && geo.base_color.empty() && geo.triangles.size() > mesh.triangles.size()) {
            geo.base_color.assign(geo.triangles.size() - mesh.triangles.size(), kDefaultAlbedo);
            geo.corner_normals.assign(3 * geo.base_color.size(), glm::vec3(0.0f));
        }
        if (!colors.empty() || !geo.base_color.empty()) {
            if (colors.empty()) {
                colors.assign(mesh.triangles.size(), kDefaultAlbedo);
                normals.assign(3 * mesh.triangles.size(), glm::vec3(0.0f));
            }
            geo.base_color.insert(geo.base_color.end(), colors.begin(), colors.end());
            geo.corner_normals.insert(geo.corner_normals.end(), normals.begin(), normals.end());
        }
    }
    add_ground_plane(scene, spec.ground);
    if (scene.ground_triangles > 0)
        for (const glm::vec3& v : geo.triangles.back())
            if (!within_coordinate_limit(v))
                throw InputError(fmt::format(
                    "{}: the ground plane ({} scene diagonals wide) reaches beyond +-2^60 (about "
                    "1.15e18); make it smaller or leave it out",
                    spec.source.empty() ? spec.meshes.front().file.string() : spec.source,
                    2 * spec.ground.size));
    return scene;
}

void add_ground_plane(LoadedScene& scene, const GroundSpec& ground) {
    auto& geo = scene.geometry;
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (const Triangle& t : geo.triangles)
        for (const glm::vec3& v : t) {
            lo = glm::min(lo, v);
            hi = glm::max(hi, v);
        }
    if (ground.enabled && !geo.triangles.empty()) {
        const float half = ground.size * glm::length(hi - lo);
        const float z = ground.height.value_or(lo.z);
        const glm::vec2 c = 0.5f * (glm::vec2(lo) + glm::vec2(hi));
        const glm::vec3 a(c.x - half, c.y - half, z), b(c.x + half, c.y - half, z),
            d(c.x + half, c.y + half, z), e(c.x - half, c.y + half, z);
        // Counter-clockwise seen from above: the normal points up, towards typical lights.
        geo.triangles.push_back({a, b, d});
        geo.triangles.push_back({a, d, e});
        geo.caster.push_back(ground.caster ? 1 : 0);
        geo.caster.push_back(ground.caster ? 1 : 0);
        if (!geo.base_color.empty()) {
            geo.base_color.insert(geo.base_color.end(), 2, kGroundAlbedo);
            geo.corner_normals.insert(geo.corner_normals.end(), 6, glm::vec3(0.0f, 0.0f, 1.0f));
        }
        scene.ground_triangles = 2;
        for (const glm::vec3& v : {a, d}) {
            lo = glm::min(lo, v);
            hi = glm::max(hi, v);
        }
    }
    scene.bounds_min = lo;
    scene.bounds_max = hi;
}

LoadedScene load_scene_input(const std::filesystem::path& input, const MeshSceneOptions& opt) {
    std::string ext = input.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".json") {
        SceneSpec spec = parse_scene_file(input);
        spec.max_memory_bytes = opt.max_memory_bytes;
        spec.progress = opt.progress;
        return load_scene(spec);
    }
    SceneSpec spec;
    spec.max_memory_bytes = opt.max_memory_bytes;
    spec.progress = opt.progress;
    spec.meshes.push_back({input, up_transform(opt.up.value_or(default_up_axis(input))), true, {}});
    spec.ground.enabled = opt.ground;
    return load_scene(spec);
}

}  // namespace gridshadow
