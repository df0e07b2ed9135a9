#include "frame_dump.hpp"

#include <charconv>
#include <cstring>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "atomic_file.hpp"
#include "error.hpp"
#include "light_samples.hpp"
#include "npy.hpp"

namespace gridshadow {

WrittenDump write_frame_dump(const std::filesystem::path& dir, const FrameImages& f, const ShadowGrid& grid,
                             const RenderSettings& settings, int max_texture_size) {
    const SceneGeometry& scene = grid.data().scene;
    WrittenDump out;
    out.dir = dir;
    std::error_code ec;
    out.created_dir = !std::filesystem::exists(dir, ec);
    std::filesystem::create_directories(dir, ec);
    if (ec) throw InputError(fmt::format("{}: cannot create: {}", dir.string(), ec.message()));
    const auto h = static_cast<std::size_t>(f.height), w = static_cast<std::size_t>(f.width);
    // Each file is listed before it is written: an atomic write that fails leaves nothing, one
    // that succeeded is removed with the rest when a later one fails.
    auto file = [&](const char* name) {
        out.files.push_back(dir / name);
        return out.files.back();
    };
    try {
        write_npy(file("position.npy"), std::span<const float>(f.position), {h, w, 3});
        // The shadow ray each pixel traced: the origin the shader used and its t_max.
        std::vector<float> origin(h * w * 3), t_max(h * w);
        for (std::size_t i = 0; i < h * w; ++i) {
            for (std::size_t k = 0; k < 3; ++k) origin[3 * i + k] = f.ray[4 * i + k];
            t_max[i] = f.ray[4 * i + 3];
        }
        write_npy(file("ray_origin.npy"), std::span<const float>(origin), {h, w, 3});
        write_npy(file("ray_t_max.npy"), std::span<const float>(t_max), {h, w});
        write_npy(file("triangle.npy"), std::span<const int32_t>(f.triangle), {h, w});
        write_npy(file("shadow.npy"), std::span<const uint8_t>(f.shadow), {h, w});
        // With --cost: cells visited and triangles tested per pixel, for heat maps and profiling.
        if (!f.cost.empty()) write_npy(file("cost.npy"), std::span<const uint32_t>(f.cost), {h, w, 2});
        // An area light: each pixel's sample answers and its first sample's segment.
        if (!f.samples.empty()) {
            write_npy(file("samples.npy"), std::span<const uint32_t>(f.samples), {h, w, 4});
            write_npy(file("sample_ray.npy"), std::span<const float>(f.sample_ray), {h, w, 4});
        }
        std::vector<float> tris;
        tris.reserve(scene.triangles.size() * 9);
        for (const Triangle& t : scene.triangles)
            for (const glm::vec3& v : t) tris.insert(tris.end(), {v.x, v.y, v.z});
        write_npy(file("triangles.npy"), std::span<const float>(tris), {scene.triangles.size(), 3, 3});
        write_npy(file("caster.npy"), std::span<const uint8_t>(scene.caster), {scene.caster.size()});
        const Light& light = settings.light;
        const glm::vec3 l = light.value, e = settings.camera.eye;
        auto array = [](glm::vec3 v) { return nlohmann::json{v.x, v.y, v.z}; };
        nlohmann::json meta;
        switch (light.shape) {
            case LightShape::point:
                meta["light"] = light.directional ? nlohmann::json{{"type", "directional"}, {"direction", array(l)}}
                                                  : nlohmann::json{{"type", "point"}, {"position", array(l)}};
                break;
            case LightShape::sphere:
                meta["light"] = {{"type", "sphere"}, {"center", array(l)}, {"radius", light.radius}};
                break;
            case LightShape::rect:
                meta["light"] = {{"type", "rect"}, {"corner", array(l)}, {"edge_u", array(light.edge_u)},
                                 {"edge_v", array(light.edge_v)}};
                break;
            case LightShape::sun:
                meta["light"] = {{"type", "sun"}, {"direction", array(l)}, {"angle_radians", light.radius}};
                break;
        }
        if (light.is_area()) {
            meta["samples"] = settings.samples;
            meta["first_sample"] = settings.first_sample;
        }
        meta["camera"] = {{"eye", {e.x, e.y, e.z}},
                          {"target", {settings.camera.target.x, settings.camera.target.y, settings.camera.target.z}}};
        meta["method"] = std::string(method_name(settings.method));
        meta["max_texture_size"] = max_texture_size;
        meta["width"] = f.width;
        meta["height"] = f.height;
        const std::string text = meta.dump(2) + "\n";
        write_file_atomically(file("meta.json"), std::as_bytes(std::span(text)));
    } catch (const std::runtime_error& e) {
        remove_dump(out);
        throw InputError(e.what());  // the message names the file
    } catch (...) {
        remove_dump(out);
        throw;
    }
    return out;
}

void remove_dump(const WrittenDump& dump) noexcept {
    std::error_code ec;
    for (const std::filesystem::path& p : dump.files) std::filesystem::remove(p, ec);
    if (dump.created_dir) std::filesystem::remove(dump.dir, ec);  // only if empty: nothing else of the user's
}

}  // namespace gridshadow

namespace gridshadow {
namespace {

// Reads a .npy (format 1.x/2.x, C order) with the expected dtype; returns its shape.
template <class T>
std::vector<std::size_t> read_npy(const std::filesystem::path& path, const char* dtype, std::vector<T>& out) {
    const std::string name = path.string();
    const auto bytes = read_file_bytes(path, std::size_t{4} << 30);
    auto fail = [&](const std::string& why) -> void { throw InputError(fmt::format("{}: {}", name, why)); };
    if (bytes.size() < 10 || std::memcmp(bytes.data(), "\x93NUMPY", 6) != 0) fail("not a .npy file");
    const auto major = static_cast<uint8_t>(bytes[6]);
    std::size_t header_len = 0, at = 0;
    if (major == 1) {
        header_len = static_cast<uint8_t>(bytes[8]) | (static_cast<std::size_t>(static_cast<uint8_t>(bytes[9])) << 8);
        at = 10;
    } else if (major == 2 || major == 3) {
        if (bytes.size() < 12) fail("truncated header");
        for (int k = 0; k < 4; ++k) header_len |= static_cast<std::size_t>(static_cast<uint8_t>(bytes[8 + k])) << (8 * k);
        at = 12;
    } else {
        fail(fmt::format("unsupported .npy version {}", major));
    }
    if (at + header_len > bytes.size()) fail("truncated header");
    const std::string header(reinterpret_cast<const char*>(bytes.data() + at), header_len);
    if (header.find(fmt::format("'descr': '{}'", dtype)) == std::string::npos)
        fail(fmt::format("dtype is not '{}'", dtype));
    if (header.find("'fortran_order': False") == std::string::npos) fail("not C order");
    const auto open = header.find("'shape': (");
    if (open == std::string::npos) fail("no shape");
    const auto close = header.find(')', open);
    if (close == std::string::npos) fail("unterminated shape");
    std::vector<std::size_t> shape;
    const std::string dims = header.substr(open + 10, close - open - 10);
    // Every element must be in the file, so the count can never exceed its size: checking that
    // as we go also keeps the product from overflowing.
    std::size_t count = 1;
    for (std::size_t pos = 0; pos < dims.size();) {
        while (pos < dims.size() && (dims[pos] == ' ' || dims[pos] == ',')) ++pos;
        if (pos >= dims.size()) break;
        std::size_t d = 0;
        const auto [end, ec] = std::from_chars(dims.data() + pos, dims.data() + dims.size(), d);
        if (ec != std::errc{} || end == dims.data() + pos)
            fail(fmt::format("bad shape '({})'", dims));
        shape.push_back(d);
        if (d != 0 && count > bytes.size() / sizeof(T) / d)
            fail(fmt::format("shape ({}) needs more data than the file holds", dims));
        count *= d;
        pos = static_cast<std::size_t>(end - dims.data());
    }
    const std::size_t data_at = at + header_len;
    if (bytes.size() - data_at != count * sizeof(T))
        fail(fmt::format("{} data bytes for shape of {} elements", bytes.size() - data_at, count));
    out.resize(count);
    if (count) std::memcpy(out.data(), bytes.data() + data_at, count * sizeof(T));
    return shape;
}

glm::vec3 json_vec3(const nlohmann::json& j, const std::string& file) {
    if (!j.is_array() || j.size() != 3) throw InputError(fmt::format("{}: expected [x, y, z]", file));
    return {j[0].get<float>(), j[1].get<float>(), j[2].get<float>()};
}

}  // namespace

FrameDump read_frame_dump(const std::filesystem::path& dir) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
        throw InputError(fmt::format("{}: {}", dir.string(),
                                     std::filesystem::exists(dir, ec) ? "not a directory (expected a --dump DIR)"
                                                                      : "no such directory"));
    FrameDump d;
    FrameImages& f = d.frame;
    const auto s_shadow = read_npy(dir / "shadow.npy", "|u1", f.shadow);
    if (s_shadow.size() != 2) throw InputError(fmt::format("{}: expected shape (H, W)", (dir / "shadow.npy").string()));
    if (s_shadow[0] < 1 || s_shadow[1] < 1 || s_shadow[0] > 16384 || s_shadow[1] > 16384)
        throw InputError(fmt::format("{}: image size {}x{} is outside 1..16384", (dir / "shadow.npy").string(),
                                     s_shadow[1], s_shadow[0]));
    f.height = static_cast<int>(s_shadow[0]);
    f.width = static_cast<int>(s_shadow[1]);
    auto expect = [&](const std::vector<std::size_t>& got, std::vector<std::size_t> want, const char* file) {
        if (got != want) throw InputError(fmt::format("{}: shape does not match shadow.npy", (dir / file).string()));
    };
    const auto H = s_shadow[0], W = s_shadow[1];
    expect(read_npy(dir / "triangle.npy", "<i4", f.triangle), {H, W}, "triangle.npy");
    expect(read_npy(dir / "position.npy", "<f4", f.position), {H, W, 3}, "position.npy");
    std::vector<float> origin, t_max;
    expect(read_npy(dir / "ray_origin.npy", "<f4", origin), {H, W, 3}, "ray_origin.npy");
    expect(read_npy(dir / "ray_t_max.npy", "<f4", t_max), {H, W}, "ray_t_max.npy");
    f.ray.resize(H * W * 4);
    for (std::size_t i = 0; i < H * W; ++i) {
        for (std::size_t k = 0; k < 3; ++k) f.ray[4 * i + k] = origin[3 * i + k];
        f.ray[4 * i + 3] = t_max[i];
    }
    std::vector<float> tris;
    const auto s_tris = read_npy(dir / "triangles.npy", "<f4", tris);
    if (s_tris.size() != 3 || s_tris[1] != 3 || s_tris[2] != 3)
        throw InputError(fmt::format("{}: expected shape (T, 3, 3)", (dir / "triangles.npy").string()));
    expect(read_npy(dir / "caster.npy", "|u1", d.scene.caster), {s_tris[0]}, "caster.npy");
    d.scene.triangles.resize(s_tris[0]);
    for (std::size_t t = 0; t < s_tris[0]; ++t)
        for (std::size_t k = 0; k < 3; ++k)
            d.scene.triangles[t][k] = glm::vec3(tris[9 * t + 3 * k], tris[9 * t + 3 * k + 1], tris[9 * t + 3 * k + 2]);
    for (int32_t id : f.triangle)
        if (id < -1 || id >= static_cast<int32_t>(s_tris[0]))
            throw InputError(fmt::format("{}: triangle id {} out of range", (dir / "triangle.npy").string(), id));
    const std::string meta_name = (dir / "meta.json").string();
    std::ifstream in(dir / "meta.json");
    if (!in) throw InputError(fmt::format("{}: cannot open", meta_name));
    try {
        const nlohmann::json meta = nlohmann::json::parse(in);
        const auto& light = meta.at("light");
        const std::string type = light.at("type").get<std::string>();
        if (type == "point") {
            d.light = {false, json_vec3(light.at("position"), meta_name)};
        } else if (type == "directional") {
            d.light = {true, json_vec3(light.at("direction"), meta_name)};
        } else if (type == "sphere") {
            d.light = {false, json_vec3(light.at("center"), meta_name), LightShape::sphere, light.at("radius").get<float>()};
        } else if (type == "rect") {
            d.light = {false, json_vec3(light.at("corner"), meta_name), LightShape::rect, 0.0f,
                       json_vec3(light.at("edge_u"), meta_name), json_vec3(light.at("edge_v"), meta_name)};
        } else if (type == "sun") {
            d.light = {true, json_vec3(light.at("direction"), meta_name), LightShape::sun,
                       light.at("angle_radians").get<float>()};
        } else {
            throw InputError(fmt::format("{}: unknown light type '{}'", meta_name, type));
        }
        if (d.light.is_area()) {
            if (const std::string why = area_light_problem(d.light); !why.empty())
                throw InputError(fmt::format("{}: the {} light: {}", meta_name, type, why));
            d.samples = meta.at("samples").get<int>();
            d.first_sample = meta.at("first_sample").get<int>();
            if (d.samples < 1 || d.samples > kMaxLightSamples || d.first_sample < 0)
                throw InputError(fmt::format("{}: samples {} or first_sample {} out of range", meta_name, d.samples,
                                             d.first_sample));
            const std::filesystem::path samples_file = dir / "samples.npy", ray_file = dir / "sample_ray.npy";
            expect(read_npy(samples_file, "<u4", f.samples), {H, W, 4}, "samples.npy");
            expect(read_npy(ray_file, "<f4", f.sample_ray), {H, W, 4}, "sample_ray.npy");
        }
        d.eye = json_vec3(meta.at("camera").at("eye"), meta_name);
        d.method = meta.at("method").get<std::string>();
        d.max_texture_size = meta.value("max_texture_size", 0);
    } catch (const nlohmann::json::exception& e) {
        throw InputError(fmt::format("{}: {}", meta_name, e.what()));
    }
    return d;
}

}  // namespace gridshadow
