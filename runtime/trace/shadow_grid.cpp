#include <gridshadow/shadow_grid.hpp>

#include <algorithm>

#include <glm/common.hpp>

#include "bvh_traverse.hpp"
#include "cpu_traverse.hpp"
#include "grid.hpp"
#include "grid_file.hpp"

namespace gridshadow {

ShadowGrid::ShadowGrid(std::shared_ptr<const GridScene> data, double build_seconds, std::optional<SceneCounts> counts)
    : data_(std::move(data)), build_seconds_(build_seconds), counts_(counts) {}

ShadowGrid ShadowGrid::load(const std::filesystem::path& path) {
    return ShadowGrid(std::make_shared<const GridScene>(read_grid_file(path)));
}

void ShadowGrid::save(const std::filesystem::path& path) const { (void)write_grid_file(path, *data_); }

std::size_t ShadowGrid::triangle_count() const { return data_->scene.triangles.size(); }

std::size_t ShadowGrid::caster_count() const {
    return static_cast<std::size_t>(std::count(data_->scene.caster.begin(), data_->scene.caster.end(), uint8_t{1}));
}

Bounds ShadowGrid::bounds() const {
    Bounds b{glm::vec3(INFINITY), glm::vec3(-INFINITY)};
    for (const Triangle& t : data_->scene.triangles)
        for (const glm::vec3& v : t) b = {glm::min(b.lo, v), glm::max(b.hi, v)};
    return data_->scene.triangles.empty() ? Bounds{} : b;
}

Bounds ShadowGrid::caster_bounds() const { return gridshadow::caster_bounds(data_->scene); }

uint32_t ShadowGrid::budget() const { return data_->grid.budget; }

glm::ivec3 ShadowGrid::coarse_resolution() const { return data_->grid.coarse.resolution; }

std::size_t ShadowGrid::subgrid_count() const { return data_->grid.subgrids.size(); }

bool ShadowGrid::occluded(glm::vec3 origin, glm::vec3 dir, float t_max, int exclude_id) const {
    const ShadowRay ray{origin, dir, t_max, exclude_id};
    return data_->bvh.empty() ? trace_shadow_ray_cpu(*data_, ray) : trace_shadow_ray_bvh_cpu(*data_, ray);
}

}  // namespace gridshadow
