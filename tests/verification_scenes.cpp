#include "verification_scenes.hpp"

#include "bvh_build.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "degenerate.hpp"
#include "grid_builder.hpp"
#include "scene.hpp"
#include "scene_textures.hpp"

namespace gridshadow::test {
namespace {

const std::filesystem::path kSource = GRIDSHADOW_SOURCE_DIR;

// One directory per test: CTest runs tests as parallel processes, and two of them rewriting the
// same scene or shader file while the other reads it would be a flaky failure.
std::filesystem::path temp_dir() {
    const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
    const auto d = std::filesystem::path(::testing::TempDir()) /
                   (std::string("verification_scenes_") + (test ? test->test_suite_name() + std::string("_") + test->name() : "none"));
    std::filesystem::create_directories(d);
    return d;
}

std::filesystem::path write_obj(const std::string& name, const std::vector<glm::vec3>& v,
                                const std::vector<glm::ivec3>& f) {
    const auto path = temp_dir() / name;
    std::ofstream out(path);
    for (const glm::vec3& p : v) out << fmt::format("v {:.9g} {:.9g} {:.9g}\n", p.x, p.y, p.z);
    for (const glm::ivec3& t : f) out << fmt::format("f {} {} {}\n", t.x + 1, t.y + 1, t.z + 1);
    return path;
}

std::filesystem::path slivers() {
    // 300 long thin triangles in a fan, tilted, floating above z = 0.
    std::vector<glm::vec3> v;
    std::vector<glm::ivec3> f;
    for (int i = 0; i < 300; ++i) {
        const float a = 0.021f * static_cast<float>(i);
        const glm::vec3 c(0.0f, 0.0f, 0.6f + 0.3f * std::sin(3.0f * a));
        const glm::vec3 d(std::cos(a), std::sin(a), 0.2f);
        const glm::vec3 w(-std::sin(a) * 0.004f, std::cos(a) * 0.004f, 0.0f);
        const int b = static_cast<int>(v.size());
        v.push_back(c + 0.1f * d);
        v.push_back(c + 2.0f * d);
        v.push_back(c + 2.0f * d + w);
        f.push_back({b, b + 1, b + 2});
    }
    // A foot so the scene stands on the ground.
    const int b = static_cast<int>(v.size());
    v.insert(v.end(), {glm::vec3(-0.05f, -0.05f, 0.0f), glm::vec3(0.05f, -0.05f, 0.0f), glm::vec3(0.0f, 0.05f, 0.6f)});
    f.push_back({b, b + 1, b + 2});
    return write_obj("slivers.obj", v, f);
}

std::filesystem::path sheet() {
    // A wavy open sheet, vertices on a 1/8 grid with z on a 1/16 grid (all dyadic: segments
    // through its vertices and edge midpoints can be built exactly).
    std::vector<glm::vec3> v;
    std::vector<glm::ivec3> f;
    const int n = 16;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            v.push_back(glm::vec3(i / 8.0f - 1.0f, j / 8.0f - 1.0f, 1.0f + static_cast<float>((i * 7 + j * 3) % 5) / 16.0f));
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const int a = j * (n + 1) + i;
            f.push_back({a, a + 1, a + n + 2});
            f.push_back({a, a + n + 2, a + n + 1});
        }
    // Legs to the ground, so the ground is placed under it.
    const int b = static_cast<int>(v.size());
    v.insert(v.end(), {glm::vec3(-1.0f, -1.0f, 0.0f), glm::vec3(-0.95f, -1.0f, 0.0f), glm::vec3(-1.0f, -1.0f, 1.0f)});
    f.push_back({b, b + 1, b + 2});
    return write_obj("sheet.obj", v, f);
}

std::filesystem::path touching() {
    const auto path = temp_dir() / "touching.json";
    std::filesystem::copy_file(kSource / "meshes/cube.obj", temp_dir() / "cube.obj",
                               std::filesystem::copy_options::overwrite_existing);
    // Two unit cubes sharing the face x = 0.5, the second one a little higher.
    std::ofstream(path) << R"({"meshes": [{"file": "cube.obj"}, {"file": "cube.obj", "translate": [1, 0, 0.25]}]})";
    return path;
}

std::filesystem::path stadium() {
    // The teapot on a ground that casts and reaches far beyond it: the ground spans every
    // coarse cell, so sub-grids list it in their shared lists and hug the teapot.
    const auto path = temp_dir() / "stadium.json";
    std::ofstream(path) << R"({"meshes": [{"file": ")" << (kSource / "meshes/teapot.obj").string()
                        << R"("}], "ground": {"size": 20, "caster": true}})";
    return path;
}

}  // namespace

SceneGeometry verification_scene(const std::string& name) {
    std::filesystem::path input;
    if (name == "teapot") input = kSource / "meshes/teapot.obj";
    else if (name == "five_cubes") input = kSource / "meshes/five_cubes.json";
    else if (name == "slivers") input = slivers();
    else if (name == "sheet") input = sheet();
    else if (name == "touching") input = touching();
    else if (name == "stadium") input = stadium();
    else if (name == "rock") input = kSource / "meshes/rock.glb";
    else throw std::invalid_argument(name);
    return load_scene_input(input, {}).geometry;
}

glm::vec3 transform_direction(glm::vec3 d, double degrees) {
    const glm::dmat4 r = glm::rotate(glm::dmat4(1.0), glm::radians(degrees), glm::normalize(glm::dvec3(1, 2, 3)));
    return glm::vec3(glm::dvec3(r * glm::dvec4(glm::dvec3(d), 0.0)));
}

glm::vec3 transform_point(glm::vec3 p, glm::dvec3 translate, double scale, double degrees) {
    const glm::dmat4 r = glm::rotate(glm::dmat4(1.0), glm::radians(degrees), glm::normalize(glm::dvec3(1, 2, 3)));
    return glm::vec3(translate + glm::dvec3(r * glm::dvec4(scale * glm::dvec3(p), 1.0)));
}

SceneGeometry transformed(const SceneGeometry& s, glm::dvec3 translate, double scale, double degrees) {
    SceneGeometry out;
    for (std::size_t i = 0; i < s.triangles.size(); ++i) {
        Triangle t = s.triangles[i];
        for (glm::vec3& v : t) v = transform_point(v, translate, scale, degrees);
        if (is_exactly_degenerate(t)) continue;
        out.triangles.push_back(t);
        out.caster.push_back(s.caster[i]);
    }
    return out;
}

Bounds focus_bounds(const SceneGeometry& scene) {
    SceneGeometry objects = scene;
    const std::size_t n = scene.triangles.size() >= 3 ? scene.triangles.size() - 2 : scene.triangles.size();
    objects.triangles.resize(n);
    objects.caster.resize(n);
    return caster_bounds(objects);
}

FrameDump render_dump(const SceneGeometry& scene, const VerifyRun& run) {
    GridScene gs{scene, {}};
    BuildOptions opt;
    opt.margin_scale = run.margin_scale;
    BuildReport report;
    switch (run.method) {
        case Method::twolevel:
            opt.budget = run.budget;
            gs.grid = build_grid(scene, opt, report);
            break;
        case Method::uniform:
            opt.uniform_resolution = run.uniform_resolution;
            gs.grid = build_grid(scene, opt, report);
            break;
        case Method::bvh:
            gs.grid = single_cell_grid(scene);
            gs.bvh = build_bvh(scene);
            break;
        default: gs.grid = single_cell_grid(scene);
    }
    if (run.edit_grid) run.edit_grid(gs);
    const Bounds casters = focus_bounds(scene);
    RenderSettings rs;
    rs.width = rs.height = run.size;
    rs.method = run.method;
    rs.camera = run.camera ? *run.camera : frame_camera(casters, 1.0f);
    rs.light = run.light ? *run.light : default_light(casters);
    if (run.shader_dir) rs.shader_dir = *run.shader_dir;
    rs.walk.emulate_loop_cap = run.emulate_loop_cap;
    rs.samples = run.samples;
    rs.first_sample = run.first_sample;
    rs.beam_test = run.beam_test;
    RenderHooks hooks;
    hooks.extra_bindings = run.extra_bindings;
    TextureLimits limits = query_texture_limits();
    if (run.max_texture_size) limits = limits.capped(run.max_texture_size);
    ShadowRenderer renderer(gs, limits, rs, &hooks);
    (void)renderer.render(true);
    if (run.gpu_unfinished) *run.gpu_unfinished = renderer.last_unfinished_pixels();
    FrameDump dump;
    dump.frame = renderer.read_back(true);
    dump.scene = scene;
    dump.light = rs.light;
    dump.eye = rs.camera.eye;
    dump.samples = rs.samples;
    dump.first_sample = rs.first_sample;
    return dump;
}

CheckReport render_and_check(const SceneGeometry& scene, const VerifyRun& run) {
    return check_dump(render_dump(scene, run), run.check);
}

SoftCheckReport render_and_check_soft(const SceneGeometry& scene, const VerifyRun& run) {
    return check_soft_dump(render_dump(scene, run), run.soft_check);
}

std::string shader_dir_with(const std::vector<std::pair<std::string, std::string>>& replacements,
                            const std::string& tag) {
    const auto dir = temp_dir() / ("shaders_" + tag);
    std::filesystem::create_directories(dir);
    for (const auto& e : std::filesystem::directory_iterator(kSource / "shaders"))
        std::filesystem::copy_file(e.path(), dir / e.path().filename(), std::filesystem::copy_options::overwrite_existing);
    for (const auto& [name, path] : replacements)
        std::filesystem::copy_file(path, dir / name, std::filesystem::copy_options::overwrite_existing);
    return dir.string();
}

namespace {

// Applies (line of the original, its replacement) edits to shader `name` in `dir`.
void apply_edits(const std::string& dir, const std::string& name, const std::string& patch,
                 const std::vector<std::pair<std::string, std::string>>& edits) {
    std::ifstream orig_in(kSource / "shaders" / name);
    if (!orig_in) throw std::runtime_error("cannot read " + name);
    std::vector<std::string> lines;
    for (std::string l; std::getline(orig_in, l);) lines.push_back(l);
    if (edits.empty()) throw std::runtime_error(patch + ": no \"//- \" lines for " + name);
    for (const auto& [old, replacement] : edits) {
        const auto n = std::count(lines.begin(), lines.end(), old);
        if (n != 1)
            throw std::runtime_error(fmt::format("{}: the line \"{}\" occurs {} times in {} (expected once)", patch, old, n, name));
        *std::find(lines.begin(), lines.end(), old) = replacement.substr(0, replacement.size() - 1);
    }
    std::string text;
    for (const std::string& l : lines) text += l + "\n";
    std::ofstream(std::filesystem::path(dir) / name) << text;
}

}  // namespace

std::string shader_dir_with_patch(const std::string& name, const std::string& patch, const std::string& tag) {
    return shader_dir_with_patches(patch, tag, {}, name);
}

std::string shader_dir_with_patches(const std::string& patch, const std::string& tag,
                                    const std::vector<std::pair<std::string, std::string>>& substitutions,
                                    const std::string& first_file) {
    std::ifstream patch_in(patch);
    if (!patch_in) throw std::runtime_error("cannot read " + patch);
    // Per file, (line of the original, its replacement).
    std::vector<std::pair<std::string, std::vector<std::pair<std::string, std::string>>>> files;
    if (!first_file.empty()) files.push_back({first_file, {}});
    for (std::string l; std::getline(patch_in, l);) {
        for (const auto& [key, value] : substitutions)
            for (std::size_t at; (at = l.find(key)) != std::string::npos;) l.replace(at, key.size(), value);
        if (l.rfind("//@ ", 0) == 0) files.push_back({l.substr(4), {}});
        else if (files.empty()) continue;  // the header comment
        else if (l.rfind("//- ", 0) == 0) files.back().second.emplace_back(l.substr(4), "");
        else if (!files.back().second.empty()) files.back().second.back().second += l + "\n";
    }
    if (files.empty()) throw std::runtime_error(patch + ": no \"//@ FILE\" lines");
    const std::string dir = shader_dir_with({}, tag);
    for (const auto& [name, edits] : files) apply_edits(dir, name, patch, edits);
    return dir;
}

}  // namespace gridshadow::test
