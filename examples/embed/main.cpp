// gridshadow-embed: ray-traced shadows in a renderer that is not gridshadow's. It owns its window
// (GLFW) or offscreen context, its GL loader, its meshes, its shaders and its Blinn-Phong shading;
// gridshadow only builds the grid, uploads it and hands out the GLSL its fragment shader calls
// gs_shadow() from. docs/api.md walks through the same steps.
//
//   gridshadow-embed [--meshes DIR] [--size WxH]                      a window
//   gridshadow-embed --offscreen OUT.png [--backend osmesa|egl] [--mask MASK.png] [--save-grid G.gsg]

#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <gridshadow/gridshadow.hpp>

#include "example_scene.hpp"

namespace {

// After the include: the view ray of the pixel (Camera::pixel_rays), the id rule, gs_shadow.
const char* kFragment = R"(
in vec3 v_normal;
uniform vec3 u_eye, u_light, u_albedo;
uniform vec3 u_ray_corner, u_ray_dx, u_ray_dy;
uniform int u_first_triangle;  // this draw's first triangle in the index buffer the grid has
layout(location = 0) out vec4 o_color;
layout(location = 1) out float o_mask;
void main() {
    int id = u_first_triangle + gl_PrimitiveID;
    precise vec3 d = u_ray_corner + gl_FragCoord.x * u_ray_dx + gl_FragCoord.y * u_ray_dy;
    vec3 p = gs_view_ray_point(u_eye, d, id);
    float lit = gs_shadow(p, u_eye - p, id, u_light, false);
    vec3 n = normalize(v_normal), l = normalize(u_light - p), v = normalize(u_eye - p);
    if (dot(n, v) < 0.0) n = -n;
    float diffuse = max(dot(n, l), 0.0), specular = pow(max(dot(n, normalize(l + v)), 0.0), 48.0);
    o_color = vec4(u_albedo * (0.15 + 0.85 * lit * diffuse) + vec3(0.35 * lit * specular), 1.0);
    o_mask = lit;
}
)";

}  // namespace

int main(int argc, char** argv) try {
    const ExampleOptions opt = parse_example_options(argc, argv, GRIDSHADOW_EXAMPLE_MESHES);
    const int width = opt.width, height = opt.height;
    const std::string &offscreen = opt.offscreen, &save_grid = opt.save_grid;
    const ExampleScene scene = load_example_scene(opt.meshes);
    // 1. The grid, from the application's own buffers: triangle i of `indices` has id i.
    const gridshadow::ShadowGrid grid = gridshadow::build_shadow_grid({scene.positions, scene.indices, scene.casters});
    if (!save_grid.empty()) grid.save(save_grid);

    // 2. A context and the application's own GL loader.
    const auto context = open_example_context(opt, "gridshadow-embed");
    const gridshadow::GetProcAddress& loader = context->loader;
    const Gl gl(loader);

    // 3. The grid on the GPU, and the include in the application's own fragment shader.
    const gridshadow::GpuGrid gpu(grid, loader, {.first_texture_unit = 4});
    const GLuint program = link_program(gl, kSceneVertexShader, "#version 450 core\n" + gpu.glsl() + kFragment);
    const GLuint vao = upload_scene(gl, scene);

    // The view gridshadow-render would choose for this grid, so the two can be compared.
    const float aspect = static_cast<float>(width) / static_cast<float>(height);
    const gridshadow::Camera camera = gridshadow::frame_camera(grid.caster_bounds(), aspect);
    const gridshadow::Light light = gridshadow::default_light(grid.caster_bounds());
    const glm::mat4 clip = camera.clip_from_world(aspect, gridshadow::view_radius(camera, grid.bounds()));
    const gridshadow::PixelRays rays = camera.pixel_rays(width, height);

    GLuint fbo = 0, targets[3];
    if (!offscreen.empty()) {
        gl.glGenFramebuffers(1, &fbo);
        gl.glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        gl.glGenTextures(3, targets);
        const GLenum formats[3][3] = {{GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE}, {GL_R8, GL_RED, GL_UNSIGNED_BYTE},
                                      {GL_DEPTH_COMPONENT32F, GL_DEPTH_COMPONENT, GL_FLOAT}};
        const GLenum attach[3] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_DEPTH_ATTACHMENT};
        for (int t = 0; t < 3; ++t) {
            gl.glBindTexture(GL_TEXTURE_2D, targets[t]);
            gl.glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(formats[t][0]), width, height, 0, formats[t][1], formats[t][2], nullptr);
            gl.glFramebufferTexture2D(GL_FRAMEBUFFER, attach[t], GL_TEXTURE_2D, targets[t], 0);
        }
        const GLenum draw_buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
        gl.glDrawBuffers(2, draw_buffers);
        if (gl.glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) throw std::runtime_error("framebuffer incomplete");
    }
    gl.glEnable(GL_DEPTH_TEST);
    auto draw_frame = [&] {
        gl.glViewport(0, 0, width, height);
        const float background[4] = {0.16f, 0.18f, 0.22f, 1.0f}, no_mask[4] = {0.5f, 0.5f, 0.5f, 1.0f}, far = 1.0f;
        gl.glClearBufferfv(GL_COLOR, 0, background);
        if (fbo) gl.glClearBufferfv(GL_COLOR, 1, no_mask);
        gl.glClearBufferfv(GL_DEPTH, 0, &far);
        gl.glUseProgram(program);
        gl.glBindVertexArray(vao);
        gpu.bind(program);  // 4. before each draw: gridshadow's textures and uniforms
        gl.glUniformMatrix4fv(gl.glGetUniformLocation(program, "u_clip_from_world"), 1, GL_FALSE, glm::value_ptr(clip));
        gl.glUniform3fv(gl.glGetUniformLocation(program, "u_eye"), 1, glm::value_ptr(camera.eye));
        gl.glUniform3fv(gl.glGetUniformLocation(program, "u_light"), 1, glm::value_ptr(light.value));
        gl.glUniform3fv(gl.glGetUniformLocation(program, "u_ray_corner"), 1, glm::value_ptr(rays.corner));
        gl.glUniform3fv(gl.glGetUniformLocation(program, "u_ray_dx"), 1, glm::value_ptr(rays.dx));
        gl.glUniform3fv(gl.glGetUniformLocation(program, "u_ray_dy"), 1, glm::value_ptr(rays.dy));
        for (const Draw& d : scene.draws) {
            gl.glUniform1i(gl.glGetUniformLocation(program, "u_first_triangle"), static_cast<GLint>(d.first_triangle));
            gl.glUniform3fv(gl.glGetUniformLocation(program, "u_albedo"), 1, glm::value_ptr(d.albedo));
            gl.glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(3 * d.triangles), GL_UNSIGNED_INT,
                              reinterpret_cast<const void*>(std::uintptr_t{12} * d.first_triangle));
        }
    };
    if (offscreen.empty()) {
        run_window(*context, draw_frame);
        return 0;
    }
    draw_frame();
    write_offscreen(gl, opt);
    std::printf("%s: %dx%d, %zu triangles (%zu casters), %zu bytes of grid textures\n", offscreen.c_str(), width, height,
                grid.triangle_count(), grid.caster_count(), gpu.gpu_bytes());
    return 0;
} catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
}
