#include "focus_box.hpp"

#include <algorithm>
#include <bit>

#include <fmt/format.h>
#include <glm/common.hpp>

namespace gridshadow {
namespace {

std::string float_bits(float f) { return fmt::format("uintBitsToFloat({}u)", std::bit_cast<uint32_t>(f)); }

std::string vec3_bits(glm::vec3 v) {
    return fmt::format("vec3({}, {}, {})", float_bits(v.x), float_bits(v.y), float_bits(v.z));
}

double volume(glm::vec3 lo, glm::vec3 hi) {
    const glm::vec3 e = glm::max(hi - lo, glm::vec3(0.0f));
    return static_cast<double>(e.x) * e.y * e.z;
}

}  // namespace

std::optional<FocusBox> find_focus_box(const GridScene& gs) {
    // One cell (brute force): no walk for the pre-pass to save.
    if (gs.grid.cells.size() == 1 && gs.grid.subgrids.empty()) return std::nullopt;
    const GridLevel& c = gs.grid.coarse;
    const glm::vec3 grid_lo = c.origin, grid_hi = cell_min_corner(c, c.resolution);
    const glm::vec3 grid_extent = grid_hi - grid_lo;
    FocusBox f;
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (std::size_t i = 0; i < gs.scene.triangles.size(); ++i) {
        if (!gs.scene.caster[i]) continue;
        const Triangle& t = gs.scene.triangles[i];
        const glm::vec3 tlo = glm::min(glm::min(t[0], t[1]), t[2]), thi = glm::max(glm::max(t[0], t[1]), t[2]);
        const glm::vec3 span = thi - tlo;
        int wide = 0;
        for (int a = 0; a < 3; ++a) wide += span[a] >= kBigCasterSpan * grid_extent[a];
        if (wide >= 2) {
            if (f.big.size() == kMaxBigCasters) return std::nullopt;
            f.big.push_back(static_cast<uint32_t>(i));
        } else {
            lo = glm::min(lo, tlo);
            hi = glm::max(hi, thi);
        }
    }
    if (f.big.empty()) return std::nullopt;
    if (lo.x > hi.x) {
        // No other caster: a point outside the grid box, which only segments that leave the
        // grid towards it can cross (they are walked: the walk is exact too).
        f.lo = f.hi = grid_hi + grid_extent;
    } else {
        const float margin = 2.0f * gs.grid.delta;
        f.lo = lo - margin;
        f.hi = hi + margin;
        if (volume(f.lo, f.hi) > kFocusVolumeFraction * volume(grid_lo, grid_hi)) return std::nullopt;
    }
    return f;
}

std::string focus_defines(const std::optional<FocusBox>& focus, const SceneGeometry& scene) {
    if (!focus) return {};
    std::string d = fmt::format("#define GS_FOCUS_LO {}\n#define GS_FOCUS_HI {}\n", vec3_bits(focus->lo), vec3_bits(focus->hi));
    std::string ids, vertices;
    for (uint32_t id : focus->big) {
        ids += fmt::format("{}{}", ids.empty() ? "" : ", ", id);
        for (const glm::vec3& v : scene.triangles[id])
            vertices += fmt::format("{}{}", vertices.empty() ? "" : ", ", vec3_bits(v));
    }
    d += fmt::format("#define GS_FOCUS_BIG_IDS int[]({})\n#define GS_FOCUS_BIG_VERTICES vec3[]({})\n", ids, vertices);
    return d;
}

}  // namespace gridshadow
