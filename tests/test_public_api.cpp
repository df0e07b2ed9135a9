// The public API as a caller uses it (<gridshadow/gridshadow.hpp>): grids from triangles in memory
// with the caller's ids, one-line errors for bad buffers, and the shader include in the caller's
// own program, in the caller's context, beside the caller's own textures and state.
#include <gtest/gtest.h>

#include <glad/gl.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <regex>
#include <set>
#include <sstream>

#include <gridshadow/gridshadow.hpp>

#include "caller_context.hpp"
#include "framebuffer.hpp"
#include "grid.hpp"
#include "grid_reference.hpp"
#include "scene_textures.hpp"
#include "frame_dump.hpp"
#include "shadow_check.hpp"
#include "shader_program.hpp"

namespace gridshadow {
namespace {

const std::string kTeapotObj = std::string(GRIDSHADOW_SOURCE_DIR) + "/meshes/teapot.obj";
const std::string kFiveCubes = std::string(GRIDSHADOW_SOURCE_DIR) + "/meshes/five_cubes.json";

// The caller's own buffers: an OBJ read as positions and indices, as a renderer holds them.
struct Buffers {
    std::vector<float> positions;
    std::vector<uint32_t> indices;
};

Buffers read_obj(const std::string& path) {
    Buffers b;
    std::ifstream in(path);
    for (std::string line; std::getline(in, line);) {
        std::istringstream l(line);
        std::string tag;
        l >> tag;
        float x, y, z;
        uint32_t i, j, k;
        if (tag == "v" && l >> x >> y >> z) b.positions.insert(b.positions.end(), {x, y, z});
        if (tag == "f" && l >> i >> j >> k) b.indices.insert(b.indices.end(), {i - 1, j - 1, k - 1});
    }
    return b;
}

std::string message_of(const MeshView& m) {
    try {
        (void)build_shadow_grid(m);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(PublicApi, TriangleIdsAreTheCallersIndexBufferOrder) {
    const Buffers teapot = read_obj(kTeapotObj);
    ASSERT_EQ(teapot.indices.size(), 3u * 6400u);
    const ShadowGrid grid = build_shadow_grid({teapot.positions, teapot.indices, {}});
    // Every triangle keeps its id; the teapot's poles have degenerate ones, which cast nothing.
    EXPECT_EQ(grid.triangle_count(), 6400u);
    EXPECT_LT(grid.caster_count(), grid.triangle_count());
    EXPECT_GT(grid.caster_count(), 6000u);
    for (std::size_t t = 0; t < 6400; t += 97)
        for (int k = 0; k < 3; ++k)
            for (int a = 0; a < 3; ++a)
                ASSERT_EQ(grid.data().scene.triangles[t][k][a], teapot.positions[3 * teapot.indices[3 * t + k] + a]);
    // The file path drops the degenerate triangles instead, so its ids count the rest: both grids
    // answer every stress segment alike once ids are mapped (here: no exclusion).
    const ShadowGrid from_file = build_shadow_grid(kTeapotObj, {.ground = false});
    EXPECT_EQ(from_file.triangle_count(), grid.caster_count());
    std::size_t differ = 0, blocked = 0;
    for (ShadowRay r : test::stress_segments(grid.data(), 4000, 5)) {
        const bool a = grid.occluded(r.origin, r.dir, r.t_max, -1), b = from_file.occluded(r.origin, r.dir, r.t_max, -1);
        differ += a != b;
        blocked += a;
    }
    EXPECT_EQ(differ, 0u);
    EXPECT_GT(blocked, 400u);

    // Three triangles, the middle one degenerate: the third is still id 2, and excluding id 2
    // (the ray's own triangle) lets the ray pass, excluding 1 does not.
    const std::vector<float> p = {-1, -1, 1, 1, -1, 1, 0, 1, 1, 0, 0, 0, 1, 1, 1, 2, 2, 2, -1, -1, 2, 1, -1, 2, 0, 1, 2};
    const std::vector<uint32_t> idx = {0, 1, 2, 3, 4, 5, 6, 7, 8};
    const std::vector<uint8_t> casts = {0, 1, 1};
    const ShadowGrid three = build_shadow_grid({p, idx, casts});
    EXPECT_EQ(three.triangle_count(), 3u);
    EXPECT_EQ(three.caster_count(), 1u);  // 0 receives only, 1 is degenerate
    const glm::vec3 o(0.0f, -0.2f, 1.5f), up(0.0f, 0.0f, 1.0f);
    EXPECT_TRUE(three.occluded(o, up, 1.0f, -1));
    EXPECT_TRUE(three.occluded(o, up, 1.0f, 1));
    EXPECT_FALSE(three.occluded(o, up, 1.0f, 2));
    EXPECT_FALSE(three.occluded(o - up, up, 1.0f, 2)) << "triangle 0 receives but does not cast";
}

TEST(PublicApi, BadBuffersAreOneLineErrors) {
    const std::vector<float> p = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const std::vector<uint32_t> tri = {0, 1, 2}, out_of_range = {0, 1, 3}, two = {0, 1};
    const std::vector<float> nan = {0, 0, 0, 1, NAN, 0, 0, 1, 0}, huge = {0, 0, 0, 1, 0, 0, 0, 2e18f, 0};
    const std::vector<float> eight = {0, 0, 0, 1, 0, 0, 0, 1};
    const std::vector<uint8_t> flags = {1, 1};
    for (const auto& [m, want] : std::vector<std::pair<MeshView, std::string>>{
             {{p, out_of_range, {}}, "mesh: triangle 0 uses vertex 3, but there are 3 vertices"},
             {{p, two, {}}, "mesh: 2 indices is not a multiple of 3"},
             {{eight, tri, {}}, "mesh: 8 position floats is not a multiple of 3"},
             {{nan, tri, {}}, "mesh: vertex 1 has coordinate nan (must be finite, at most 2^60 in magnitude)"},
             {{huge, tri, {}}, "mesh: vertex 2 has coordinate 2e+18 (must be finite, at most 2^60 in magnitude)"},
             {{p, tri, flags}, "mesh: 2 caster flags for 1 triangles"}}) {
        const std::string got = message_of(m);
        EXPECT_EQ(got, want);
        EXPECT_EQ(got.find('\n'), std::string::npos);
    }
    EXPECT_EQ(message_of({p, tri, {}}), "");
    try {
        (void)ShadowGrid::load("/nonexistent/x.gsg");
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/x.gsg: ", 0), 0u) << e.what();
    }
}

// Other grids over the same scene: every triangle keeps its id and caster flag, every answer
// stays the reference walk's, and each grid is the kind that was asked for.
TEST(PublicApi, RebuildKeepsTheSceneAndBuildsTheAskedGrid) {
    const Buffers teapot = read_obj(kTeapotObj);
    const ShadowGrid grid = build_shadow_grid({teapot.positions, teapot.indices, {}});
    EXPECT_EQ(grid.budget(), 32u);
    EXPECT_GT(grid.build_seconds(), 0.0);
    BuildSettings dense;
    dense.coarse_density = 1.0;
    const ShadowGrid fine = rebuild_shadow_grid(grid, {.budget = 8});
    const ShadowGrid uniform = rebuild_shadow_grid(grid, {.uniform_resolution = 16});
    const ShadowGrid one = rebuild_shadow_grid(grid, {.single_cell = true});
    const ShadowGrid dense_grid = rebuild_shadow_grid(grid, dense);
    EXPECT_EQ(fine.budget(), 8u);
    EXPECT_GT(fine.subgrid_count(), grid.subgrid_count());
    EXPECT_EQ(uniform.coarse_resolution(), glm::ivec3(16));
    EXPECT_EQ(uniform.subgrid_count(), 0u);
    EXPECT_EQ(one.coarse_resolution(), glm::ivec3(1));
    EXPECT_EQ(one.subgrid_count(), 0u);
    EXPECT_EQ(one.budget(), 0u);
    const auto cells = [](const ShadowGrid& g) {
        const glm::ivec3 r = g.coarse_resolution();
        return static_cast<long>(r.x) * r.y * r.z;
    };
    EXPECT_GT(cells(dense_grid), 16 * cells(grid)) << "64 times the default density";
    const auto rays = test::stress_segments(grid.data(), 3000, 7);
    for (const ShadowGrid* g : {&fine, &uniform, &one, &dense_grid}) {
        EXPECT_EQ(g->triangle_count(), grid.triangle_count());
        EXPECT_EQ(g->caster_count(), grid.caster_count());
        EXPECT_EQ(g->bounds().lo, grid.bounds().lo);
        EXPECT_EQ(g->bounds().hi, grid.bounds().hi);
        std::size_t differ = 0;
        for (const ShadowRay& r : rays)
            differ += g->occluded(r.origin, r.dir, r.t_max, r.exclude) != grid.occluded(r.origin, r.dir, r.t_max, r.exclude);
        EXPECT_EQ(differ, 0u);
    }
    for (const auto& [settings, want] : std::vector<std::pair<BuildSettings, std::string>>{
             {{.budget = 0}, "mesh: the triangle budget must be at least 1"},
             {{.coarse_density = 0.0}, "mesh: the coarse density 0 is not a positive number"},
             {{.coarse_density = NAN}, "mesh: the coarse density nan is not a positive number"}}) {
        try {
            (void)rebuild_shadow_grid(grid, settings);
            ADD_FAILURE() << "no error for: " << want;
        } catch (const InputError& e) {
            EXPECT_EQ(std::string(e.what()), want);
        }
    }
}

// The caller's side of the include: its own program (GLSL 4.50, its own #version), its own
// segment texture on unit 0, its own target; one segment per pixel, answered by gs_occluded.
class CallerProgram {
public:
    CallerProgram(const GpuGrid& gpu, const std::vector<ShadowRay>& rays, const std::string* include = nullptr)
        : count_(static_cast<int>(rays.size())) {
        std::vector<float> texels;
        for (const ShadowRay& r : rays)
            texels.insert(texels.end(), {r.origin.x, r.origin.y, r.origin.z, r.t_max, r.dir.x, r.dir.y, r.dir.z,
                                         static_cast<float>(r.exclude)});
        glGenBuffers(1, &buffer_);
        glBindBuffer(GL_TEXTURE_BUFFER, buffer_);
        glBufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(texels.size() * 4), texels.data(), GL_STATIC_DRAW);
        glGenTextures(1, &texture_);
        glBindTexture(GL_TEXTURE_BUFFER, texture_);
        glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, buffer_);
        const std::string fragment = "#version 450 core\n" + (include ? *include : gpu.glsl()) + R"(
uniform samplerBuffer u_my_segments;
uniform int u_columns, u_count;
out uint o_answer;  // gs_occlusion + 1: 0 unknown, 1 clear, 2 blocked
void main() {
    int i = int(gl_FragCoord.y) * u_columns + int(gl_FragCoord.x);
    if (i >= u_count) { o_answer = 3u; return; }
    vec4 a = texelFetch(u_my_segments, 2 * i), b = texelFetch(u_my_segments, 2 * i + 1);
    o_answer = uint(gs_occlusion(a.xyz, b.xyz, a.w, int(b.w)) + 1);
}
)";
        const std::string vertex = "#version 450 core\nvoid main() { vec2 p = vec2((gl_VertexID & 1) * 4 - 1, (gl_VertexID & 2) * 2 - 1); gl_Position = vec4(p, 0.0, 1.0); }\n";
        program_ = ShaderProgram(ProgramSources{"caller", {{"caller.vert", vertex}}, {{"caller.frag", fragment}}, {}, ""});
        glGenVertexArrays(1, &vao_);
    }
    ~CallerProgram() {
        glDeleteVertexArrays(1, &vao_);
        glDeleteTextures(1, &texture_);
        glDeleteBuffers(1, &buffer_);
    }
    [[nodiscard]] GLuint id() const { return program_.id(); }
    std::vector<uint8_t> trace(const GpuGrid& gpu) const {
        const int columns = 256, rows = (count_ + columns - 1) / columns;
        Framebuffer out(columns, rows, {GL_R32UI}, false);
        out.bind();
        glUseProgram(program_.id());
        gpu.bind(program_.id());
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_BUFFER, texture_);
        glUniform1i(glGetUniformLocation(program_.id(), "u_my_segments"), 0);
        glUniform1i(glGetUniformLocation(program_.id(), "u_columns"), columns);
        glUniform1i(glGetUniformLocation(program_.id(), "u_count"), count_);
        glBindVertexArray(vao_);
        glDrawArrays(GL_TRIANGLES, 0, 3);
        const std::vector<uint32_t> px = out.read_color<uint32_t>(0);  // row 0 = top
        std::vector<uint8_t> got(static_cast<std::size_t>(count_));
        for (int i = 0; i < count_; ++i)
            got[static_cast<std::size_t>(i)] = static_cast<uint8_t>(px[static_cast<std::size_t>((rows - 1 - i / columns) * columns + i % columns)]);
        return got;
    }

private:
    int count_;
    GLuint buffer_ = 0, texture_ = 0, vao_ = 0;
    ShaderProgram program_;
};

class PublicApiGl : public test::CallerContext {};

// Answers (gs_occlusion + 1) that are not the CPU walk's; unknown ones (0) count as wrong unless
// `unknown` collects them.
std::size_t mismatches(const std::vector<uint8_t>& got, const ShadowGrid& grid, const std::vector<ShadowRay>& rays,
                       std::size_t* unknown = nullptr) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        if (unknown && got[i] == 0) {
            ++*unknown;
            continue;
        }
        n += got[i] != (grid.occluded(rays[i].origin, rays[i].dir, rays[i].t_max, rays[i].exclude) ? 2 : 1);
    }
    return n;
}

// gs_occluded in the caller's program answers as the CPU reference walk on the stress segments,
// for two grids in one context at once (the teapot from the caller's buffers, five cubes from a
// file), at any texture size; a program bound to the other grid is caught.
TEST_F(PublicApiGl, IncludeAnswersAsTheReferenceWalkForTwoGridsInOneContext) {
    const Buffers teapot = read_obj(kTeapotObj);
    const ShadowGrid a = build_shadow_grid({teapot.positions, teapot.indices, {}});
    const ShadowGrid b = build_shadow_grid(kFiveCubes);
    const auto rays_a = test::stress_segments(a.data(), 6000, 11), rays_b = test::stress_segments(b.data(), 6000, 12);
    for (int max_size : {0, 64}) {
        SCOPED_TRACE(::testing::Message() << "max texture size " << max_size);
        const GpuGrid gpu_a(a, loader(), {.first_texture_unit = 4, .max_texture_size = max_size});
        const GpuGrid gpu_b(b, loader(), {.first_texture_unit = 9, .max_texture_size = max_size});
        const CallerProgram program_a(gpu_a, rays_a), program_b(gpu_b, rays_b);
        for (int round = 0; round < 2; ++round) {  // interleaved: each bind() is all a draw needs
            EXPECT_EQ(mismatches(program_a.trace(gpu_a), a, rays_a), 0u);
            EXPECT_EQ(mismatches(program_b.trace(gpu_b), b, rays_b), 0u);
        }
        const std::vector<uint8_t> blocked = program_a.trace(gpu_a);
        EXPECT_GT(std::count(blocked.begin(), blocked.end(), 2), 600);
        EXPECT_FALSE(gpu_a.may_cut_walks());
        // The teapot's program given the cubes' textures (same layout only at 64: skip the other).
        if (max_size == 0) continue;
        const std::size_t wrong = mismatches(program_a.trace(gpu_b), a, rays_a);
        std::cout << "[ broken   ] the teapot's program bound to the cubes' grid: " << wrong << " of " << rays_a.size()
                  << " answers differ\n";
        EXPECT_GT(wrong, rays_a.size() / 20);
    }
}

// The tools' renderer from the public side: built from a ShadowGrid that the caller drops right
// away (the renderer keeps what it needs), with the caller's loader. Its frame is judged by the
// exact reference, and packing the grid into 64-texel pages changes the pages, not one pixel.
TEST_F(PublicApiGl, RendererFromAShadowGridDrawsAnExactFrame) {
    RenderSettings rs;
    rs.width = rs.height = 192;
    std::unique_ptr<ShadowRenderer> whole, paged;
    SceneGeometry scene;
    glm::vec3 scene_lo{0.0f}, scene_hi{0.0f};
    {
        const ShadowGrid grid = build_shadow_grid(kTeapotObj);  // with the ground it shadows
        rs.camera = frame_camera(grid.caster_bounds(), 1.0f);
        rs.light = default_light(grid.caster_bounds());
        scene = grid.data().scene;
        scene_lo = grid.caster_bounds().lo;
        scene_hi = grid.caster_bounds().hi;
        whole = std::make_unique<ShadowRenderer>(grid, loader(), rs);
        paged = std::make_unique<ShadowRenderer>(grid, loader(), rs, 64);
    }
    EXPECT_EQ(paged->max_texture_size(), 64);
    EXPECT_GT(whole->max_texture_size(), 64);
    EXPECT_GT(paged->texture_pages(), whole->texture_pages());
    (void)whole->render(true);
    (void)paged->render(false);
    FrameDump dump;
    dump.frame = whole->read_back(true);
    EXPECT_EQ(paged->read_back(false).shadow, dump.frame.shadow);
    dump.scene = scene;
    dump.light = rs.light;
    dump.eye = rs.camera.eye;
    const CheckReport r = check_dump(dump);
    EXPECT_GT(r.traced, 10000u);
    EXPECT_GT(r.reference_shadowed, 1000u);
    EXPECT_TRUE(r.passed()) << r.holes << " holes, " << r.acne << " acne";
    // The check bites: the same frame judged as if lit from a little aside.
    FrameDump aside = dump;
    aside.light.value += glm::vec3(0.1f * Bounds{scene_lo, scene_hi}.diagonal(), 0.0f, 0.0f);
    const CheckReport moved = check_dump(aside);
    std::cout << "[ broken   ] judged with the light moved aside: " << moved.holes << " holes, " << moved.acne << " acne\n";
    EXPECT_GT(moved.holes + moved.acne, 50u);
    EXPECT_THROW((void)paged->read_back(true), std::logic_error) << "its frame recorded no positions";
}

// A guest in the caller's context: the upload leaves the caller's bindings, unpack state and
// active unit as they were; bind() changes only its own units' textures.
TEST_F(PublicApiGl, UploadAndBindLeaveTheCallersStateAlone) {
    GLuint mine[3];
    glGenTextures(3, mine);
    GLuint pbo = 0, tbo = 0;
    glGenBuffers(1, &pbo);
    glGenBuffers(1, &tbo);
    glActiveTexture(GL_TEXTURE3);
    glBindTexture(GL_TEXTURE_2D_ARRAY, mine[0]);
    glBindTexture(GL_TEXTURE_BUFFER, mine[1]);
    glBindBuffer(GL_TEXTURE_BUFFER, tbo);
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, pbo);
    glBufferData(GL_PIXEL_UNPACK_BUFFER, 64, nullptr, GL_STREAM_DRAW);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 7);
    glActiveTexture(GL_TEXTURE4);
    glBindTexture(GL_TEXTURE_2D, mine[2]);  // a unit the grid will use: bind() may change it
    glActiveTexture(GL_TEXTURE3);
    auto get = [](GLenum e) {
        GLint v = 0;
        glGetIntegerv(e, &v);
        return v;
    };
    const std::vector<GLenum> state = {GL_ACTIVE_TEXTURE, GL_TEXTURE_BINDING_2D_ARRAY, GL_TEXTURE_BINDING_BUFFER,
                                       GL_TEXTURE_BUFFER_BINDING, GL_PIXEL_UNPACK_BUFFER_BINDING, GL_UNPACK_ALIGNMENT,
                                       GL_UNPACK_ROW_LENGTH, GL_CURRENT_PROGRAM};
    std::vector<GLint> before;
    for (GLenum e : state) before.push_back(get(e));
    const ShadowGrid grid = build_shadow_grid(kFiveCubes);
    const GpuGrid gpu(grid, loader(), {.first_texture_unit = 4});
    for (std::size_t i = 0; i < state.size(); ++i) EXPECT_EQ(get(state[i]), before[i]) << "after the upload, state " << i;
    const CallerProgram program(gpu, test::stress_segments(grid.data(), 10, 3));  // binds things of its own
    glActiveTexture(GL_TEXTURE3);
    glBindTexture(GL_TEXTURE_BUFFER, mine[1]);
    glBindBuffer(GL_TEXTURE_BUFFER, tbo);
    glUseProgram(0);
    before.clear();
    for (GLenum e : state) before.push_back(get(e));
    gpu.bind(program.id());
    for (std::size_t i = 0; i < state.size(); ++i) EXPECT_EQ(get(state[i]), before[i]) << "after bind(), state " << i;
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    glDeleteTextures(3, mine);
    glDeleteBuffers(1, &pbo);
    glDeleteBuffers(1, &tbo);
}

// What an include cannot do: texture units beyond the context's are refused in one line; walks a
// loop cap cuts cannot be resumed, so they answer "unknown" (-1), never a silent hole: on
// llvmpipe's own cap (one cell of 70,000 triangles the segments pass beside: every walk is cut),
// and under an emulated cap on the teapot, where every known answer is the CPU walk's. Without
// the notice (the broken variant) the cut walks come back clear: holes.
TEST_F(PublicApiGl, CutWalksAnswerUnknownNeverAHole) {
    const ShadowGrid cubes = build_shadow_grid(kFiveCubes);
    GLint units = 0;
    glGetIntegerv(GL_MAX_COMBINED_TEXTURE_IMAGE_UNITS, &units);
    try {
        const GpuGrid gpu(cubes, loader(), {.first_texture_unit = units - 2});
        ADD_FAILURE() << "no error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
    }
    try {
        GpuGrid(cubes, loader()).bind(4242);
        ADD_FAILURE() << "no error";
    } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()), "gridshadow: bind(4242): not a program");
    }
    const Buffers teapot = read_obj(kTeapotObj);
    const ShadowGrid grid = build_shadow_grid({teapot.positions, teapot.indices, {}});
    const auto rays = test::stress_segments(grid.data(), 6000, 17);
    const GpuGrid capped(grid, loader(), {.emulate_loop_cap = 40});
    EXPECT_TRUE(capped.may_cut_walks());
    const CallerProgram program(capped, rays);
    std::size_t unknown = 0;
    EXPECT_EQ(mismatches(program.trace(capped), grid, rays, &unknown), 0u);
    std::cout << "[ cut      ] emulated cap of 40: " << unknown << " of " << rays.size() << " answers unknown, every other the CPU walk's\n";
    EXPECT_GT(unknown, rays.size() / 50);
    std::vector<ShadowRay> blocked_rays;
    for (const ShadowRay& r : rays)
        if (grid.occluded(r.origin, r.dir, r.t_max, r.exclude)) blocked_rays.push_back(r);
    // The notice removed: a cut walk answers clear.
    const std::string source = capped.glsl();
    const std::string notice = "    if (g_cut) return -1;\n";
    ASSERT_NE(source.find(notice), std::string::npos);
    std::string broken = source;
    broken.erase(broken.find(notice), notice.size());
    const CallerProgram holes(capped, blocked_rays, &broken);
    std::size_t unknown_blocked = 0;
    const std::size_t wrong = mismatches(holes.trace(capped), grid, blocked_rays, &unknown_blocked);
    std::cout << "[ broken   ] without the notice: " << wrong << " of " << blocked_rays.size() << " blocked segments clear\n";
    EXPECT_GT(wrong, 0u);

    if (!query_texture_limits().ieee_arithmetic) return;  // llvmpipe's own cap
    std::vector<float> p;
    std::vector<uint32_t> idx;
    for (int i = 0; i < 70000; ++i) {
        const float x = 1e-4f * static_cast<float>(i);
        p.insert(p.end(), {x, 0, 0, x + 1e-4f, 0, 0, x, 1e-4f, 0});
        idx.insert(idx.end(), {3u * i, 3u * i + 1, 3u * i + 2});
    }
    BuildSettings one_cell;
    one_cell.uniform_resolution = 1;
    const ShadowGrid dense = build_shadow_grid({p, idx, {}}, one_cell);
    const GpuGrid gpu(dense, loader());
    EXPECT_TRUE(gpu.may_cut_walks());
    std::vector<ShadowRay> beside;
    for (int i = 0; i < 64; ++i)
        beside.push_back({glm::vec3(-0.5f + 0.01f * static_cast<float>(i % 8), 0.5f, -0.5f), glm::vec3(0, 0, 1), 1.0f, -1});
    const CallerProgram cut(gpu, beside);
    const std::vector<uint8_t> answers = cut.trace(gpu);
    EXPECT_EQ(std::count(answers.begin(), answers.end(), 0), 64) << "llvmpipe's cap no longer cuts these walks";
}

// The names the include defines outside gs_/GS_/Gs (in its disabled #if blocks too) are the ones
// docs/api.md lists as reserved, so a caller knows every name it must avoid.
TEST_F(PublicApiGl, IncludeNamesAreTheDocumentedOnes) {
    const ShadowGrid grid = build_shadow_grid(kFiveCubes);
    const GpuGrid gpu(grid, loader());
    std::ifstream doc_file(std::string(GRIDSHADOW_SOURCE_DIR) + "/docs/api.md");
    const std::string doc((std::istreambuf_iterator<char>(doc_file)), std::istreambuf_iterator<char>());
    const std::size_t begin = doc.find("<!-- reserved -->"), end = doc.find("<!-- /reserved -->");
    ASSERT_NE(begin, std::string::npos);
    ASSERT_NE(end, std::string::npos);
    const std::string reserved = doc.substr(begin, end - begin);
    const std::regex definition(R"(^(?:struct\s+(\w+)|(?:const\s+)?\w+\s+(\w+)\s*(?:\(|=|;)))");
    std::set<std::string> names;
    std::istringstream text(gpu.glsl());
    for (std::string line; std::getline(text, line);) {
        std::smatch m;
        if (line.starts_with("uniform") || line.starts_with("return") || !std::regex_search(line, m, definition)) continue;
        const std::string name = m[1].matched ? m[1].str() : m[2].str();
        if (name.starts_with("gs_") || name.starts_with("GS_") || name.starts_with("Gs")) continue;
        names.insert(name);
    }
    EXPECT_GT(names.size(), 20u);
    for (const std::string& n : names) EXPECT_NE(reserved.find("`" + n + "`"), std::string::npos) << n << " is not listed";
}

}  // namespace
}  // namespace gridshadow
