#include "bench_scenes.hpp"

#include <cstdio>
#include <stdexcept>

#include "degenerate.hpp"
#include "render_inputs.hpp"
#include "scene.hpp"
#include "teapot_tessellate.hpp"

namespace gridshadow::bench {

SceneGeometry teapot_casters(const std::string& source_dir, int level) {
    const PatchMesh mesh = tessellate_patch_file(source_dir + "/meshes/teapot.bpt", level);
    std::vector<glm::vec3> v;
    v.reserve(mesh.vertices.size());
    for (const std::string& s : mesh.vertices) {
        glm::vec3 p;
        if (std::sscanf(s.c_str(), "%f %f %f", &p.x, &p.y, &p.z) != 3) throw std::runtime_error("bad vertex");
        v.push_back(p);
    }
    SceneGeometry g;
    for (const auto& f : mesh.faces) {
        const Triangle t{v[static_cast<std::size_t>(f[0])], v[static_cast<std::size_t>(f[1])], v[static_cast<std::size_t>(f[2])]};
        if (is_exactly_degenerate(t)) continue;
        g.triangles.push_back(t);
        g.caster.push_back(1);
    }
    return g;
}

BenchScene make_bench_scene(const std::string& name, const std::string& source_dir) {
    BenchScene s;
    s.name = name;
    auto with_ground = [](SceneGeometry casters, float size, bool ground_casts) {
        LoadedScene ls;
        ls.geometry = std::move(casters);
        GroundSpec g;
        g.size = size;
        g.caster = ground_casts;
        add_ground_plane(ls, g);
        return ls.geometry;
    };
    if (name == "teapot") {
        s.geometry = load_scene_input(source_dir + "/meshes/teapot.obj", {}).geometry;
    } else if (name == "five_cubes") {
        s.geometry = load_scene_input(source_dir + "/meshes/five_cubes.json", {}).geometry;
    } else if (name == "teapot_100k") {
        s.geometry = with_ground(teapot_casters(source_dir, 40), 1.5f, false);
    } else if (name == "teapot_1m") {
        s.geometry = with_ground(teapot_casters(source_dir, 125), 1.5f, false);
    } else if (name == "city_block" || name == "room") {  // glTF scenes with their own ground
        s.geometry = load_scene_input(source_dir + "/meshes/" + name + ".glb", {.up = std::nullopt, .ground = false}).geometry;
    } else if (name == "stadium") {
        s.geometry = with_ground(teapot_casters(source_dir, 10), 60.0f, true);
    } else {
        throw std::invalid_argument("unknown bench scene " + name);
    }
    SceneGeometry focus_only;
    const std::size_t n = name == "stadium" ? s.geometry.triangles.size() - 2 : s.geometry.triangles.size();
    focus_only.triangles.assign(s.geometry.triangles.begin(), s.geometry.triangles.begin() + static_cast<std::ptrdiff_t>(n));
    focus_only.caster.assign(s.geometry.caster.begin(), s.geometry.caster.begin() + static_cast<std::ptrdiff_t>(n));
    s.focus = caster_bounds(focus_only);
    return s;
}

}  // namespace gridshadow::bench
