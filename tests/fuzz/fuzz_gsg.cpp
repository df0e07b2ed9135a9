// libFuzzer target for the .gsg reader: parse_grid_scene on the bytes as they are, and again with
// every checksum recomputed (a random mutation almost always breaks one, so without the repair
// the checks behind them would rarely run). A file the reader accepts then goes where a rendered
// one goes on the CPU: texture packing at a small limit (many pages) and shadow rays through the
// CPU mirror of the traversal. Expected refusals are InputError; any other exception, a crash, a
// sanitizer report (an out-of-range read the validation missed), a leak or a hang is a finding.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "cpu_traverse.hpp"
#include "surface_point.hpp"
#include "crc32.hpp"
#include "error.hpp"
#include "grid_file.hpp"
#include "scene_packing.hpp"

namespace {

using namespace gridshadow;

// Layout offsets (runtime/format/grid_file.hpp): magic 8, version 4, field bytes 4, fields 84,
// section count 4, 5 entries of 36 bytes (name 16, offset 8, size 8, crc 4), header crc 4.
constexpr std::size_t kTableAt = 8 + 4 + 4 + 84 + 4;
constexpr std::size_t kEntryBytes = 16 + 8 + 8 + 4;
constexpr std::size_t kSections = 5;
constexpr std::size_t kHeaderCrcAt = kTableAt + kSections * kEntryBytes;

template <class T>
T load(const std::vector<std::byte>& b, std::size_t at) {
    T v;
    std::memcpy(&v, b.data() + at, sizeof(T));
    return v;
}
void store(std::vector<std::byte>& b, std::size_t at, uint32_t v) {
    std::memcpy(b.data() + at, &v, sizeof v);
}

// Recomputes each section's CRC where its entry lies inside the file, then the header's.
bool repair_checksums(std::vector<std::byte>& b) {
    if (b.size() < kHeaderCrcAt + 4) return false;
    for (std::size_t i = 0; i < kSections; ++i) {
        const std::size_t e = kTableAt + i * kEntryBytes;
        const auto offset = load<uint64_t>(b, e + 16), size = load<uint64_t>(b, e + 24);
        if (offset > b.size() || size > b.size() - offset) continue;
        store(b, e + 32, crc32(std::span(b).subspan(offset, size)));
    }
    store(b, kHeaderCrcAt, crc32(std::span(b).first(kHeaderCrcAt)));
    return true;
}

void use(const GridScene& gs) {
    TextureLimits limits;
    limits.max_buffer_texels = 64 * 64;
    limits.max_size = 64;
    limits.max_layers = 2048;
    try {
        (void)pack_scene(gs, limits);
    } catch (const InputError&) {  // too large for these limits: refused with a message
    }
    const auto& tris = gs.scene.triangles;
    if (tris.empty()) return;
    // From a few triangles' centroids towards a light above the grid and along the axes.
    const glm::vec3 lo = gs.grid.coarse.origin;
    const glm::vec3 hi = lo + glm::vec3(gs.grid.coarse.resolution) * gs.grid.coarse.cell_size;
    const std::array<glm::vec3, 3> lights = {0.5f * (lo + hi) + glm::vec3(0, 0, 2) * (hi - lo), hi,
                                             glm::vec3(lo.x, hi.y, lo.z)};
    for (std::size_t i = 0; i < std::min<std::size_t>(tris.size(), 8); ++i) {
        const Triangle& t = tris[i];
        const glm::vec3 c = (t[0] + t[1] + t[2]) / 3.0f;
        for (const glm::vec3& light : lights) {
            ShadowRay ray;
            ray.origin = offset_ray_origin(c, glm::vec3(0, 0, 1), 0.0f);
            ray.dir = light - ray.origin;
            ray.exclude = static_cast<int>(i);
            if (!std::isfinite(ray.dir.x + ray.dir.y + ray.dir.z)) continue;
            std::vector<VisitedCell> visited;
            (void)trace_shadow_ray_cpu(gs, ray, {}, nullptr, &visited);
        }
    }
}

void parse_and_use(std::span<const std::byte> bytes) {
    GridScene gs;
    try {
        gs = parse_grid_scene(bytes, "input.gsg");
    } catch (const InputError&) {
        return;
    }
    use(gs);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto* first = reinterpret_cast<const std::byte*>(data);
    parse_and_use({first, size});
    std::vector<std::byte> repaired(first, first + size);
    if (repair_checksums(repaired)) parse_and_use(repaired);
    return 0;
}
