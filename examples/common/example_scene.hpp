#pragma once
// What both examples have and gridshadow does not give them: their meshes in one vertex and
// index buffer (the teapot, a cube beside it, a ground that receives but casts nothing), drawn
// one draw call each, and the small GL and PNG chores of any renderer.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include <gridshadow/gl_context.hpp>

#include "gl_functions.hpp"

struct Draw {
    unsigned first_triangle, triangles;  // in the index buffer: the grid's ids start at first_triangle
    glm::vec3 albedo;
};

struct ExampleScene {
    std::vector<float> positions, normals;  // xyz per vertex; normals area-weighted, for shading
    std::vector<uint32_t> indices;
    std::vector<uint8_t> casters;
    std::vector<Draw> draws;
};

/// The teapot and the cube from `meshes_dir` (OBJ files), and the ground.
[[nodiscard]] ExampleScene load_example_scene(const std::string& meshes_dir);

/// Common options: --meshes DIR, --size WxH, --offscreen OUT.png, --backend osmesa|egl,
/// --mask MASK.png (the shadow: 255 lit, 0 shadowed, 128 no geometry), --save-grid G.gsg.
struct ExampleOptions {
    std::string meshes, offscreen, mask, save_grid, backend = "osmesa";
    int width = 800, height = 600;
};
[[nodiscard]] ExampleOptions parse_example_options(int argc, char** argv, const std::string& default_meshes);

/// The vertex shader both examples draw the scene with: positions (attribute 0) through
/// u_clip_from_world, normals (attribute 1) passed on as v_normal.
extern const char* const kSceneVertexShader;

/// Compiles and links a program; throws std::runtime_error with the driver's log.
[[nodiscard]] GLuint link_program(const Gl& gl, const std::string& vertex, const std::string& fragment);

/// The scene's vertex array: positions at attribute 0, normals at 1, the index buffer bound.
[[nodiscard]] GLuint upload_scene(const Gl& gl, const ExampleScene& scene);

/// Writes `pixels` (bottom row first, as glReadPixels gives them) as a PNG, top row first.
void write_png(const std::string& path, const std::vector<uint8_t>& pixels, int width, int height, int components);

/// The application's GL context: its own GLFW window (4.5 core), or with --offscreen one of
/// gridshadow's offscreen contexts (OSMesa, EGL); `loader` is its getProcAddress either way.
struct ExampleContext {
    std::unique_ptr<gridshadow::GlContext> offscreen;
    GLFWwindow* window = nullptr;
    gridshadow::GetProcAddress loader;
    ExampleContext() = default;
    ExampleContext(const ExampleContext&) = delete;
    ExampleContext& operator=(const ExampleContext&) = delete;
    ~ExampleContext();
};
[[nodiscard]] std::unique_ptr<ExampleContext> open_example_context(const ExampleOptions& options, const char* title);

/// Draws frames into the window until it is closed.
void run_window(const ExampleContext& context, const std::function<void()>& draw_frame);

/// Reads colour attachments 0 (RGBA) and 1 (the shadow mask, R) of the bound framebuffer and
/// writes them to --offscreen and --mask.
void write_offscreen(const Gl& gl, const ExampleOptions& options);
