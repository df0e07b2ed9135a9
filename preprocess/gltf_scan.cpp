#include "gltf_scan.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "error.hpp"
#include "memory_limit.hpp"

namespace gridshadow {
namespace {

using json = nlohmann::json;

constexpr std::uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr std::uint32_t kChunkJson = 0x4E4F534A;
constexpr std::uint32_t kChunkBin = 0x004E4942;

class Scan {
public:
    explicit Scan(const std::filesystem::path& path) : path_(path) {}

    [[noreturn]] void fail(const std::string& reason) const {
        throw InputError(fmt::format("{}: {}", path_.string(), reason));
    }

    // The file's bytes: all of a .gltf, the header and chunks of a .glb.
    std::vector<char> read_all() const {
        std::ifstream in(path_, std::ios::binary);
        if (!in) fail("cannot open the file");
        std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        if (in.bad()) fail("cannot read the file");
        return bytes;
    }

    // A .glb: header, JSON chunk, optional BIN chunk, each within the file and as long as it says.
    json parse_glb(const std::vector<char>& b) {
        const auto u32 = [&](std::size_t at) {
            std::uint32_t v = 0;
            std::memcpy(&v, b.data() + at, 4);
            return v;
        };
        if (b.size() < 12) fail(fmt::format("truncated GLB: {} bytes, shorter than its 12-byte header", b.size()));
        if (u32(0) != kGlbMagic) fail("not a GLB file (no 'glTF' magic)");
        if (u32(4) != 2) fail(fmt::format("GLB version {} (only glTF 2.0 is read)", u32(4)));
        if (u32(8) != b.size())
            fail(fmt::format("truncated GLB: the header says {} bytes, the file has {}", u32(8), b.size()));
        std::size_t at = 12;
        std::optional<json> doc;
        for (int chunk = 0; at < b.size(); ++chunk) {
            if (b.size() - at < 8) fail(fmt::format("truncated GLB: chunk {} has no complete header", chunk));
            const std::uint64_t length = u32(at), type = u32(at + 4);
            if (length > b.size() - at - 8)
                fail(fmt::format("truncated GLB: chunk {} says {} bytes, {} remain", chunk, length, b.size() - at - 8));
            if (chunk == 0) {
                if (type != kChunkJson) fail("GLB: the first chunk is not JSON");
                doc = parse_json(std::string_view(b.data() + at + 8, length));
            } else if (chunk == 1 && type == kChunkBin) {
                bin_length_ = length;
                bin_offset_ = at + 8;
            }
            at += 8 + length;
        }
        if (!doc) fail("GLB without a JSON chunk");
        return *doc;
    }

    json parse_json(std::string_view text) const {
        try {
            return json::parse(text);
        } catch (const json::exception& e) {  // parse_error, and out_of_range for numbers beyond double
            std::string what = e.what();
            std::replace(what.begin(), what.end(), '\n', ' ');
            fail(fmt::format("not glTF: the JSON does not parse ({})", what));
        }
    }

    // A non-negative integer field, at most 2^53 (JSON numbers beyond it are not exact).
    std::uint64_t count(const json& obj, const char* key, const std::string& where, std::optional<std::uint64_t> fallback) const {
        if (!obj.contains(key)) {
            if (!fallback) fail(fmt::format("{} has no \"{}\"", where, key));
            return *fallback;
        }
        const json& v = obj[key];
        if (!v.is_number_integer() || (v.is_number_integer() && !v.is_number_unsigned() && v.get<std::int64_t>() < 0) ||
            v.get<double>() > 9007199254740992.0)
            fail(fmt::format("{}.{} is not a count (a non-negative integer up to 2^53)", where, key));
        return v.get<std::uint64_t>();
    }

    // An index into the top-level array `array` (of `size` entries).
    std::size_t index(const json& obj, const char* key, const std::string& where, std::size_t size, const char* array) const {
        const std::uint64_t i = count(obj, key, where, std::nullopt);
        if (i >= size) fail(fmt::format("{}.{} is {}, but there are {} {}", where, key, i, size, array));
        return static_cast<std::size_t>(i);
    }

    static const json& array_of(const json& doc, const char* key) {
        static const json empty = json::array();
        return doc.contains(key) && doc[key].is_array() ? doc[key] : empty;
    }

    void check_top_level(const json& doc) const {
        if (!doc.is_object() || !doc.contains("asset") || !doc["asset"].is_object() || !doc["asset"].contains("version") ||
            !doc["asset"]["version"].is_string())
            fail("not glTF: no asset.version");
        const std::string version = doc["asset"]["version"].get<std::string>();
        if (version.rfind("2.", 0) != 0) fail(fmt::format("glTF version {} (only 2.x is read)", version));
        for (const char* key : {"nodes", "meshes", "accessors", "bufferViews", "buffers", "scenes"})
            if (doc.contains(key) && !doc[key].is_array()) fail(fmt::format("\"{}\" is not an array", key));
    }

    // Extensions a reader may not ignore. Those about materials, textures and lights leave the
    // triangles as they are (assimp reads them or drops the look only); any other changes what
    // the accessors mean (compression, quantization, instancing) and is refused.
    void check_required_extensions(const json& doc) const {
        for (const json& e : array_of(doc, "extensionsRequired")) {
            if (!e.is_string()) fail("extensionsRequired holds a non-string");
            const std::string name = e.get<std::string>();
            const bool look_only = name.rfind("KHR_materials_", 0) == 0 || name.rfind("KHR_texture_", 0) == 0 ||
                                   name.rfind("EXT_texture_", 0) == 0 || name == "KHR_lights_punctual";
            if (!look_only)
                fail(fmt::format("requires the extension {}, which changes the geometry and is not supported", name));
        }
    }

    // Every node has at most one parent and no node is its own ancestor; no path is deeper than
    // kMaxGltfDepth.
    void check_hierarchy(const json& doc) const {
        const json& nodes = array_of(doc, "nodes");
        const std::size_t n = nodes.size();
        std::vector<std::ptrdiff_t> parent(n, -1);
        for (std::size_t i = 0; i < n; ++i) {
            const std::string where = fmt::format("nodes[{}]", i);
            if (!nodes[i].is_object()) fail(where + " is not an object");
            if (nodes[i].contains("mesh")) (void)index(nodes[i], "mesh", where, array_of(doc, "meshes").size(), "meshes");
            if (!nodes[i].contains("children")) continue;
            if (!nodes[i]["children"].is_array()) fail(where + ".children is not an array");
            for (const json& c : nodes[i]["children"]) {
                const json holder = {{"child", c}};
                const std::size_t k = index(holder, "child", where + ".children[]", n, "nodes");
                if (k == i) fail(fmt::format("{} is its own child: the hierarchy has a cycle", where));
                if (parent[k] >= 0)
                    fail(fmt::format("nodes[{}] has two parents (nodes[{}] and nodes[{}]): the hierarchy is not a tree", k,
                                     parent[k], i));
                parent[k] = static_cast<std::ptrdiff_t>(i);
            }
        }
        // Walk up from each node: a cycle never reaches a root, a deep chain exceeds the limit.
        std::vector<int> depth(n, -1);
        for (std::size_t i = 0; i < n; ++i) {
            std::vector<std::size_t> chain;
            std::ptrdiff_t at = static_cast<std::ptrdiff_t>(i);
            while (at >= 0 && depth[static_cast<std::size_t>(at)] < 0) {
                chain.push_back(static_cast<std::size_t>(at));
                if (chain.size() > n) fail(fmt::format("the node hierarchy has a cycle through nodes[{}]", i));
                at = parent[static_cast<std::size_t>(at)];
            }
            int d = at >= 0 ? depth[static_cast<std::size_t>(at)] : 0;
            for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
                depth[*it] = ++d;
                if (d > kMaxGltfDepth)
                    fail(fmt::format("the node hierarchy is deeper than {} levels (at nodes[{}])", kMaxGltfDepth, *it));
            }
        }
        for (std::size_t s = 0; s < array_of(doc, "scenes").size(); ++s) {
            const json& scene = doc["scenes"][s];
            if (!scene.is_object()) fail(fmt::format("scenes[{}] is not an object", s));
            for (const json& r : array_of(scene, "nodes")) {
                const json holder = {{"node", r}};
                (void)index(holder, "node", fmt::format("scenes[{}].nodes[]", s), n, "nodes");
            }
        }
    }

    // Bytes a data: URI's base64 holds (padded or not), or nullopt where it is not base64.
    static std::optional<std::uint64_t> data_uri_bytes(const std::string& uri) {
        const auto comma = uri.find(',');
        if (comma == std::string::npos || uri.substr(0, comma).find(";base64") == std::string::npos) return std::nullopt;
        std::uint64_t chars = 0;
        for (std::size_t i = comma + 1; i < uri.size(); ++i) {
            const unsigned char c = static_cast<unsigned char>(uri[i]);
            if (std::isalnum(c) || c == '+' || c == '/') ++chars;
            else if (c != '=') return std::nullopt;
        }
        return chars * 3 / 4;  // 6 bits a character
    }

    static std::vector<char> base64_decoded(const std::string& text) {
        std::vector<char> out;
        std::uint32_t bits = 0;
        int held = 0;
        for (const char c : text) {
            int v = -1;
            if (c >= 'A' && c <= 'Z') v = c - 'A';
            else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
            else if (c >= '0' && c <= '9') v = c - '0' + 52;
            else if (c == '+') v = 62;
            else if (c == '/') v = 63;
            if (v < 0) continue;
            bits = (bits << 6) | static_cast<std::uint32_t>(v);
            held += 6;
            if (held >= 8) {
                held -= 8;
                out.push_back(static_cast<char>((bits >> held) & 0xFF));
            }
        }
        return out;
    }

    static std::string percent_decoded(const std::string& uri) {
        std::string out;
        for (std::size_t i = 0; i < uri.size(); ++i) {
            if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
                std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
                out += static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
                i += 2;
            } else {
                out += uri[i];
            }
        }
        return out;
    }

    // Each buffer holds at least its byteLength: the GLB's BIN chunk, a data: URI or a file
    // beside the glTF.
    std::vector<std::uint64_t> check_buffers(const json& doc, bool glb, const std::vector<char>& file) {
        std::vector<std::uint64_t> lengths;
        const json& buffers = array_of(doc, "buffers");
        for (std::size_t i = 0; i < buffers.size(); ++i) {
            const std::string where = fmt::format("buffers[{}]", i);
            if (!buffers[i].is_object()) fail(where + " is not an object");
            const std::uint64_t length = count(buffers[i], "byteLength", where, std::nullopt);
            std::uint64_t holds = 0;
            if (!buffers[i].contains("uri")) {
                if (!glb || i != 0) fail(where + " has no uri (only a GLB's first buffer may be its BIN chunk)");
                if (!bin_length_) fail(where + " is the GLB's BIN chunk, but the file has none");
                holds = *bin_length_;
                if (holds < length)
                    fail(fmt::format("{}: the GLB's BIN chunk is {} bytes, shorter than the buffer's byteLength {}", where,
                                     holds, length));
                data_.emplace_back(file.begin() + static_cast<std::ptrdiff_t>(bin_offset_),
                                   file.begin() + static_cast<std::ptrdiff_t>(bin_offset_ + length));
            } else {
                if (!buffers[i]["uri"].is_string()) fail(where + ".uri is not a string");
                const std::string uri = buffers[i]["uri"].get<std::string>();
                if (uri.rfind("data:", 0) == 0) {
                    const auto bytes = data_uri_bytes(uri);
                    if (!bytes) fail(where + ": a data: URI that is not base64");
                    holds = *bytes;
                    if (holds < length)
                        fail(fmt::format("{}: the data URI holds {} bytes, shorter than its byteLength {}", where, holds,
                                         length));
                    data_.push_back(base64_decoded(uri.substr(uri.find(',') + 1)));
                } else {
                    const std::filesystem::path file = path_.parent_path() / percent_decoded(uri);
                    std::error_code ec;
                    const auto size = std::filesystem::file_size(file, ec);
                    if (ec) fail(fmt::format("{}: {} is missing ({})", where, file.string(), ec.message()));
                    holds = size;
                    if (holds < length)
                        fail(fmt::format("{}: {} is {} bytes, shorter than its byteLength {}", where, file.string(), holds,
                                         length));
                    loaded_ += length;
                    if (loaded_ > max_memory_) fail(memory_limit_message("the buffers", loaded_, max_memory_));
                    std::ifstream in(file, std::ios::binary);
                    std::vector<char> bytes(length);
                    if (!in.read(bytes.data(), static_cast<std::streamsize>(length)))
                        fail(fmt::format("{}: cannot read {}", where, file.string()));
                    data_.push_back(std::move(bytes));
                }
            }
            lengths.push_back(length);
        }
        return lengths;
    }

    struct View {
        std::size_t buffer = 0;
        std::uint64_t offset = 0, length = 0, stride = 0;
    };
    struct Accessor {
        std::uint64_t count = 0, bytes = 0, component = 0, offset = 0;
        int component_type = 0;
        std::optional<std::size_t> view;
    };

    std::vector<View> check_views(const json& doc, const std::vector<std::uint64_t>& buffers) const {
        std::vector<View> views;
        const json& list = array_of(doc, "bufferViews");
        for (std::size_t i = 0; i < list.size(); ++i) {
            const std::string where = fmt::format("bufferViews[{}]", i);
            if (!list[i].is_object()) fail(where + " is not an object");
            const std::size_t b = index(list[i], "buffer", where, buffers.size(), "buffers");
            const std::uint64_t offset = count(list[i], "byteOffset", where, 0), length = count(list[i], "byteLength", where, std::nullopt);
            if (offset + length > buffers[b])
                fail(fmt::format("{} spans bytes {}..{}, beyond buffers[{}]'s {}", where, offset, offset + length, b,
                                 buffers[b]));
            views.push_back({b, offset, length, count(list[i], "byteStride", where, 0)});
        }
        return views;
    }

    // Each accessor's elements lie within its bufferView.
    std::vector<Accessor> check_accessors(const json& doc, const std::vector<View>& views) const {
        std::vector<Accessor> out;
        const json& list = array_of(doc, "accessors");
        for (std::size_t i = 0; i < list.size(); ++i) {
            const std::string where = fmt::format("accessors[{}]", i);
            if (!list[i].is_object()) fail(where + " is not an object");
            const std::uint64_t component_type = count(list[i], "componentType", where, std::nullopt);
            const std::uint64_t component = [&]() -> std::uint64_t {
                switch (component_type) {
                    case 5120: case 5121: return 1;
                    case 5122: case 5123: return 2;
                    case 5125: case 5126: return 4;
                    default: fail(where + ".componentType is not a glTF component type");
                }
            }();
            if (!list[i].contains("type") || !list[i]["type"].is_string()) fail(where + " has no \"type\"");
            const std::string type = list[i]["type"].get<std::string>();
            static const std::array<std::pair<const char*, std::uint64_t>, 7> kTypes{
                {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT2", 4}, {"MAT3", 9}, {"MAT4", 16}}};
            const auto t = std::find_if(kTypes.begin(), kTypes.end(), [&](const auto& k) { return type == k.first; });
            if (t == kTypes.end()) fail(fmt::format("{}.type '{}' is not a glTF accessor type", where, type));
            const std::uint64_t n = count(list[i], "count", where, std::nullopt);
            if (n == 0) fail(where + ".count is 0");
            const std::uint64_t element = component * t->second;
            out.push_back({n, n * element, component, 0, static_cast<int>(component_type), std::nullopt});
            if (!list[i].contains("bufferView")) continue;  // all zeros (or sparse): nothing to read
            const std::size_t v = index(list[i], "bufferView", where, views.size(), "bufferViews");
            const std::uint64_t stride = views[v].stride ? views[v].stride : element;
            const std::uint64_t offset = count(list[i], "byteOffset", where, 0);
            out.back().view = v;
            out.back().offset = offset;
            // offset + stride * (n - 1) + element, in long double: n may be up to 2^53.
            const long double end = static_cast<long double>(offset) + static_cast<long double>(stride) * (n - 1) + element;
            if (end > static_cast<long double>(views[v].length))
                fail(fmt::format("{}: {} elements of {} bytes need {:.0f} bytes, its bufferView {} holds {}", where, n,
                                 element, static_cast<double>(end), v, views[v].length));
        }
        return out;
    }

    // The largest index of an index accessor (read from its buffer, as assimp will).
    std::uint64_t largest_index(const Accessor& a, const std::vector<View>& views) const {
        if (!a.view) return 0;  // all zeros
        const View& v = views[*a.view];
        const std::uint64_t stride = v.stride ? v.stride : a.component;
        const std::vector<char>& data = data_[v.buffer];
        std::uint64_t most = 0;
        for (std::uint64_t k = 0; k < a.count; ++k) {
            const std::uint64_t at = v.offset + a.offset + k * stride;
            std::uint32_t value = 0;
            if (a.component_type == 5121) value = static_cast<unsigned char>(data[at]);
            else if (a.component_type == 5123) {
                std::uint16_t w;
                std::memcpy(&w, data.data() + at, 2);
                value = w;
            } else {
                std::memcpy(&value, data.data() + at, 4);
            }
            most = std::max<std::uint64_t>(most, value);
        }
        return most;
    }

    // Per mesh, the triangles its primitives hold; every index within its POSITION accessor.
    GltfScan check_meshes(const json& doc, const std::vector<Accessor>& accessors, const std::vector<View>& views,
                          std::vector<std::uint64_t>& mesh_triangles) const {
        GltfScan s;
        s.nodes = array_of(doc, "nodes").size();
        const json& meshes = array_of(doc, "meshes");
        s.meshes = meshes.size();
        long double bytes = 0;
        for (std::size_t m = 0; m < meshes.size(); ++m) {
            const std::string where = fmt::format("meshes[{}]", m);
            if (!meshes[m].is_object() || !meshes[m].contains("primitives") || !meshes[m]["primitives"].is_array())
                fail(where + " has no primitives");
            std::uint64_t triangles = 0;
            for (std::size_t p = 0; p < meshes[m]["primitives"].size(); ++p) {
                const json& prim = meshes[m]["primitives"][p];
                const std::string at = fmt::format("{}.primitives[{}]", where, p);
                if (!prim.is_object() || !prim.contains("attributes") || !prim["attributes"].is_object())
                    fail(at + " has no attributes");
                ++s.primitives;
                const Accessor& position =
                    accessors[index(prim["attributes"], "POSITION", at + ".attributes", accessors.size(), "accessors")];
                bytes += position.bytes;
                std::uint64_t corners = position.count;
                if (prim.contains("indices")) {
                    const Accessor& indices = accessors[index(prim, "indices", at, accessors.size(), "accessors")];
                    if (indices.component_type != 5121 && indices.component_type != 5123 && indices.component_type != 5125)
                        fail(at + ": indices of a component type that is not an unsigned integer");
                    bytes += indices.bytes;
                    corners = indices.count;
                    const std::uint64_t most = largest_index(indices, views);
                    if (most >= position.count)
                        fail(fmt::format("{}: index {} is beyond its {} vertices", at, most, position.count));
                }
                switch (count(prim, "mode", at, 4)) {
                    case 4:
                        if (corners % 3 != 0) fail(fmt::format("{}: {} corners is not a multiple of 3 triangles", at, corners));
                        triangles += corners / 3;
                        break;
                    case 5: case 6: triangles += corners >= 3 ? corners - 2 : 0; break;
                    case 0: case 1: case 2: case 3: break;  // points and lines
                    default: fail(at + ".mode is not a glTF primitive mode");
                }
            }
            mesh_triangles.push_back(triangles);
        }
        s.accessor_bytes = static_cast<std::uint64_t>(std::min<long double>(bytes, 1.8e19L));
        // assimp holds the file, its own copy of the data and ours while it converts.
        const long double need = 3.0L * bytes + static_cast<long double>(file_bytes_);
        if (need > static_cast<long double>(max_memory_))
            fail(memory_limit_message("reading the meshes' accessors", static_cast<std::uint64_t>(std::min<long double>(need, 1.8e19L)),
                                      max_memory_));
        return s;
    }

    // Triangles the default scene places: each mesh once per node that names it, from the
    // scene's roots (every parentless node where the file has no scenes).
    std::uint64_t placed_triangles(const json& doc, const std::vector<std::uint64_t>& mesh_triangles) const {
        const json& nodes = array_of(doc, "nodes");
        std::vector<std::size_t> stack;
        const json& scenes = array_of(doc, "scenes");
        if (!scenes.empty()) {
            const std::size_t pick = index(doc.contains("scene") ? doc : json{{"scene", 0}}, "scene", "", scenes.size(), "scenes");
            for (const json& r : array_of(scenes[pick], "nodes")) stack.push_back(r.get<std::size_t>());
        } else {
            std::vector<bool> child(nodes.size(), false);
            for (const json& n : nodes)
                for (const json& c : array_of(n, "children")) child[c.get<std::size_t>()] = true;
            for (std::size_t i = 0; i < nodes.size(); ++i)
                if (!child[i]) stack.push_back(i);
        }
        long double placed = 0;
        while (!stack.empty()) {  // a forest (check_hierarchy), so each node comes once
            const std::size_t n = stack.back();
            stack.pop_back();
            if (nodes[n].contains("mesh")) placed += mesh_triangles[nodes[n]["mesh"].get<std::size_t>()];
            for (const json& c : array_of(nodes[n], "children")) stack.push_back(c.get<std::size_t>());
        }
        return static_cast<std::uint64_t>(std::min<long double>(placed, 1.8e19L));
    }

    GltfScan run(std::uint64_t max_memory) {
        max_memory_ = max_memory;
        std::error_code ec;
        file_bytes_ = std::filesystem::file_size(path_, ec);
        if (ec) fail(fmt::format("cannot open the file ({})", ec.message()));
        if (file_bytes_ > max_memory) fail(memory_limit_message("the file", file_bytes_, max_memory));
        std::string ext = path_.extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
        const bool glb = ext == ".glb";
        const std::vector<char> bytes = read_all();
        const json doc = glb ? parse_glb(bytes) : parse_json(std::string_view(bytes.data(), bytes.size()));
        check_top_level(doc);
        check_required_extensions(doc);
        check_hierarchy(doc);
        const auto buffers = check_buffers(doc, glb, bytes);
        const auto views = check_views(doc, buffers);
        const auto accessors = check_accessors(doc, views);
        std::vector<std::uint64_t> mesh_triangles;
        GltfScan scan = check_meshes(doc, accessors, views, mesh_triangles);
        scan.triangles = placed_triangles(doc, mesh_triangles);
        return scan;
    }

private:
    std::filesystem::path path_;
    std::uint64_t file_bytes_ = 0, max_memory_ = 0, loaded_ = 0;
    std::optional<std::uint64_t> bin_length_;
    std::size_t bin_offset_ = 0;
    std::vector<std::vector<char>> data_;  // each buffer's bytes, for reading the indices
};

}  // namespace

bool is_gltf_path(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext == ".gltf" || ext == ".glb";
}

GltfScan scan_gltf(const std::filesystem::path& path, std::uint64_t max_memory_bytes) {
    Scan scan(path);
    try {
        return scan.run(max_memory_bytes);
    } catch (const nlohmann::json::exception& e) {  // a value of an unexpected type the checks missed
        std::string what = e.what();
        std::replace(what.begin(), what.end(), '\n', ' ');
        scan.fail(fmt::format("malformed glTF: {}", what));
    }
}

}  // namespace gridshadow
