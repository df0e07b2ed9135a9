#include "teapot_tessellate.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>

#include <fmt/format.h>
#include <glm/vec3.hpp>

namespace gridshadow {
namespace {

using Patch = std::array<glm::dvec3, 16>;

std::vector<Patch> read_patches(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(fmt::format("{}: cannot open", path));
    int count = 0;
    if (!(in >> count) || count <= 0 || count > 100000)
        throw std::runtime_error(fmt::format("{}: bad patch count", path));
    std::vector<Patch> patches(static_cast<std::size_t>(count));
    for (int p = 0; p < count; ++p) {
        int du = 0, dv = 0;
        if (!(in >> du >> dv) || du != 3 || dv != 3)
            throw std::runtime_error(fmt::format("{}: patch {} is not bicubic", path, p));
        for (glm::dvec3& c : patches[static_cast<std::size_t>(p)])
            if (!(in >> c.x >> c.y >> c.z))
                throw std::runtime_error(fmt::format("{}: patch {} is truncated", path, p));
    }
    return patches;
}

glm::dvec3 bezier(const glm::dvec3* p, int stride, double t) {
    const double s = 1.0 - t;
    return p[0] * (s * s * s) + p[stride] * (3.0 * s * s * t) + p[2 * stride] * (3.0 * s * t * t) +
           p[3 * stride] * (t * t * t);
}

glm::dvec3 evaluate(const Patch& patch, double u, double v) {
    std::array<glm::dvec3, 4> row;
    for (int i = 0; i < 4; ++i) row[static_cast<std::size_t>(i)] = bezier(&patch[static_cast<std::size_t>(4 * i)], 1, v);
    return bezier(row.data(), 1, u);
}

}  // namespace

PatchMesh tessellate_patch_file(const std::string& path, int level) {
    const auto patches = read_patches(path);
    PatchMesh mesh;
    mesh.patches = patches.size();
    std::map<std::string, int> index_of;
    auto vertex = [&](const glm::dvec3& p) {
        auto clean = [](double x) { return std::abs(x) < 5e-7 ? 0.0 : x; };
        std::string key = fmt::format("{:.6f} {:.6f} {:.6f}", clean(p.x), clean(p.y), clean(p.z));
        auto [it, inserted] = index_of.try_emplace(key, static_cast<int>(mesh.vertices.size()));
        if (inserted) mesh.vertices.push_back(std::move(key));
        return it->second;
    };
    for (const Patch& patch : patches) {
        std::vector<int> grid;
        for (int i = 0; i <= level; ++i)
            for (int j = 0; j <= level; ++j)
                grid.push_back(vertex(evaluate(patch, static_cast<double>(i) / level, static_cast<double>(j) / level)));
        auto at = [&](int i, int j) { return grid[static_cast<std::size_t>(i * (level + 1) + j)]; };
        for (int i = 0; i < level; ++i)
            for (int j = 0; j < level; ++j) {
                mesh.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
                mesh.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
            }
    }
    return mesh;
}

}  // namespace gridshadow
