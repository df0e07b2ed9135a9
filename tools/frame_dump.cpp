#include "frame_dump.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "atomic_file.hpp"
#include "error.hpp"
#include "npy.hpp"

namespace gridshadow {

void write_frame_dump(const std::filesystem::path& dir, const FrameImages& f, const SceneGeometry& scene,
                      const RenderSettings& settings, int max_texture_size) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw InputError(fmt::format("{}: cannot create: {}", dir.string(), ec.message()));
    const auto h = static_cast<std::size_t>(f.height), w = static_cast<std::size_t>(f.width);
    try {
        write_npy(dir / "position.npy", std::span<const float>(f.position), {h, w, 3});
        write_npy(dir / "triangle.npy", std::span<const int32_t>(f.triangle), {h, w});
        write_npy(dir / "shadow.npy", std::span<const uint8_t>(f.shadow), {h, w});
        std::vector<float> tris;
        tris.reserve(scene.triangles.size() * 9);
        for (const Triangle& t : scene.triangles)
            for (const glm::vec3& v : t) tris.insert(tris.end(), {v.x, v.y, v.z});
        write_npy(dir / "triangles.npy", std::span<const float>(tris), {scene.triangles.size(), 3, 3});
        write_npy(dir / "caster.npy", std::span<const uint8_t>(scene.caster), {scene.caster.size()});
    } catch (const std::runtime_error& e) {
        throw InputError(e.what());
    }
    const glm::vec3 l = settings.light.value, e = settings.camera.eye;
    nlohmann::json meta;
    meta["light"] = settings.light.directional
                        ? nlohmann::json{{"type", "directional"}, {"direction", {l.x, l.y, l.z}}}
                        : nlohmann::json{{"type", "point"}, {"position", {l.x, l.y, l.z}}};
    meta["camera"] = {{"eye", {e.x, e.y, e.z}},
                      {"target", {settings.camera.target.x, settings.camera.target.y, settings.camera.target.z}}};
    meta["method"] = std::string(method_name(settings.method));
    meta["max_texture_size"] = max_texture_size;
    meta["width"] = f.width;
    meta["height"] = f.height;
    const std::string text = meta.dump(2) + "\n";
    write_file_atomically(dir / "meta.json", std::as_bytes(std::span(text)));
}

}  // namespace gridshadow
