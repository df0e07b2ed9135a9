// gridshadow-deferred: ray-traced shadows in a deferred renderer that is not gridshadow's. Its own
// G-buffer pass writes each pixel's triangle id (gl_PrimitiveID plus the draw's first triangle),
// normal, albedo and depth; gridshadow's mask pass turns ids and depth into an R8 shadow mask;
// its own lighting pass reads the mask. docs/api.md, "The shadow-mask pass".
//
//   gridshadow-deferred [--meshes DIR] [--size WxH]                      a window
//   gridshadow-deferred --offscreen OUT.png [--backend osmesa|egl] [--mask MASK.png] [--save-grid G.gsg]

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

const char* kGbufferFragment = R"(#version 450 core
in vec3 v_normal;
uniform int u_first_triangle;
uniform vec3 u_albedo;
layout(location = 0) out int o_triangle;
layout(location = 1) out vec4 o_normal;
layout(location = 2) out vec4 o_albedo;
void main() {
    o_triangle = u_first_triangle + gl_PrimitiveID;  // the grid's id: the index buffer's order
    o_normal = vec4(normalize(v_normal), 0.0);
    o_albedo = vec4(u_albedo, 1.0);
}
)";

const char* kFullscreen = R"(#version 450 core
void main() { gl_Position = vec4(vec2((gl_VertexID & 1) * 4 - 1, (gl_VertexID & 2) * 2 - 1), 0.0, 1.0); }
)";

// The lighting pass: Lambert from the light, times the mask, plus ambient.
const char* kLighting = R"(#version 450 core
uniform isampler2D u_triangle;
uniform sampler2D u_normal, u_albedo, u_depth, u_mask;
uniform mat4 u_world_from_clip;
uniform vec2 u_size;
uniform vec3 u_light;
layout(location = 0) out vec4 o_color;
layout(location = 1) out float o_mask;
void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    if (texelFetch(u_triangle, px, 0).x < 0) {
        o_color = vec4(0.16, 0.18, 0.22, 1.0);
        o_mask = 0.5;
        return;
    }
    vec4 h = u_world_from_clip * vec4(gl_FragCoord.xy / u_size * 2.0 - 1.0, texelFetch(u_depth, px, 0).x * 2.0 - 1.0, 1.0);
    vec3 p = h.xyz / h.w, n = texelFetch(u_normal, px, 0).xyz;
    float lit = texelFetch(u_mask, px, 0).x;
    float diffuse = abs(dot(n, normalize(u_light - p)));
    o_color = vec4(texelFetch(u_albedo, px, 0).rgb * (0.15 + 0.85 * lit * diffuse), 1.0);
    o_mask = lit;
}
)";

GLuint texture(const Gl& gl, GLenum internal, GLenum format, GLenum type, int w, int h) {
    GLuint t;
    gl.glGenTextures(1, &t);
    gl.glBindTexture(GL_TEXTURE_2D, t);
    gl.glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internal), w, h, 0, format, type, nullptr);
    // No mipmaps: complete only with a filter that needs none (texelFetch of an incomplete
    // texture reads zeros).
    gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    return t;
}

}  // namespace

int main(int argc, char** argv) try {
    const ExampleOptions opt = parse_example_options(argc, argv, GRIDSHADOW_EXAMPLE_MESHES);
    const int width = opt.width, height = opt.height;
    const ExampleScene scene = load_example_scene(opt.meshes);
    const gridshadow::ShadowGrid grid = gridshadow::build_shadow_grid({scene.positions, scene.indices, scene.casters});
    if (!opt.save_grid.empty()) grid.save(opt.save_grid);

    const auto context = open_example_context(opt, "gridshadow-deferred");
    const gridshadow::GetProcAddress& loader = context->loader;
    const Gl gl(loader);
    gridshadow::ShadowMask mask_pass(grid, loader);

    const GLuint gbuffer = link_program(gl, kSceneVertexShader, kGbufferFragment);
    const GLuint lighting = link_program(gl, kFullscreen, kLighting);
    const GLuint vao = upload_scene(gl, scene);
    GLuint empty_vao;
    gl.glGenVertexArrays(1, &empty_vao);

    // The G-buffer (ids, normals, albedo, depth), the mask gridshadow writes, the lit image.
    const GLuint ids = texture(gl, GL_R32I, GL_RED_INTEGER, GL_INT, width, height);
    const GLuint normals = texture(gl, GL_RGBA16F, GL_RGBA, GL_FLOAT, width, height);
    const GLuint albedo = texture(gl, GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, width, height);
    const GLuint depth = texture(gl, GL_DEPTH_COMPONENT32F, GL_DEPTH_COMPONENT, GL_FLOAT, width, height);
    const GLuint mask = texture(gl, GL_R8, GL_RED, GL_UNSIGNED_BYTE, width, height);
    const GLuint color = texture(gl, GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, width, height);
    const GLuint shown_mask = texture(gl, GL_R8, GL_RED, GL_UNSIGNED_BYTE, width, height);
    GLuint fbos[2];
    gl.glGenFramebuffers(2, fbos);
    gl.glBindFramebuffer(GL_FRAMEBUFFER, fbos[0]);
    gl.glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, ids, 0);
    gl.glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, normals, 0);
    gl.glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT2, GL_TEXTURE_2D, albedo, 0);
    gl.glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, depth, 0);
    const GLenum three[3] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
    gl.glDrawBuffers(3, three);
    if (gl.glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) throw std::runtime_error("G-buffer incomplete");
    gl.glBindFramebuffer(GL_FRAMEBUFFER, fbos[1]);
    gl.glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color, 0);
    gl.glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, shown_mask, 0);
    gl.glDrawBuffers(2, three);
    if (gl.glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) throw std::runtime_error("lighting target incomplete");

    const float aspect = static_cast<float>(width) / static_cast<float>(height);
    const gridshadow::Camera camera = gridshadow::frame_camera(grid.caster_bounds(), aspect);
    const gridshadow::Light light = gridshadow::default_light(grid.caster_bounds());
    const glm::mat4 clip = camera.clip_from_world(aspect, gridshadow::view_radius(camera, grid.bounds()));
    const glm::mat4 world_from_clip = glm::inverse(clip);

    auto draw_frame = [&] {
        // 1. The application's G-buffer.
        gl.glBindFramebuffer(GL_FRAMEBUFFER, fbos[0]);
        gl.glViewport(0, 0, width, height);
        const GLint none[4] = {-1, 0, 0, 0};
        const float zero[4] = {0, 0, 0, 0}, far = 1.0f;
        gl.glClearBufferiv(GL_COLOR, 0, none);
        gl.glClearBufferfv(GL_COLOR, 1, zero);
        gl.glClearBufferfv(GL_COLOR, 2, zero);
        gl.glClearBufferfv(GL_DEPTH, 0, &far);
        gl.glEnable(GL_DEPTH_TEST);
        gl.glUseProgram(gbuffer);
        gl.glUniformMatrix4fv(gl.glGetUniformLocation(gbuffer, "u_clip_from_world"), 1, GL_FALSE, glm::value_ptr(clip));
        gl.glBindVertexArray(vao);
        for (const Draw& d : scene.draws) {
            gl.glUniform1i(gl.glGetUniformLocation(gbuffer, "u_first_triangle"), static_cast<GLint>(d.first_triangle));
            gl.glUniform3fv(gl.glGetUniformLocation(gbuffer, "u_albedo"), 1, glm::value_ptr(d.albedo));
            gl.glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(3 * d.triangles), GL_UNSIGNED_INT,
                              reinterpret_cast<const void*>(std::uintptr_t{12} * d.first_triangle));
        }
        // 2. gridshadow's mask from the ids (exact), shaded along the Camera's own view rays.
        gridshadow::MaskInputs in;
        in.width = width;
        in.height = height;
        in.world_from_clip = world_from_clip;
        in.rays = gridshadow::ViewRays{camera.eye, camera.pixel_rays(width, height)};
        in.triangle_texture = ids;
        mask_pass.render(in, light, mask);
        // 3. The application's lighting.
        gl.glBindFramebuffer(GL_FRAMEBUFFER, context->window ? 0 : fbos[1]);
        gl.glDisable(GL_DEPTH_TEST);
        gl.glUseProgram(lighting);
        const GLuint inputs[5] = {ids, normals, albedo, depth, mask};
        const char* names[5] = {"u_triangle", "u_normal", "u_albedo", "u_depth", "u_mask"};
        for (int i = 0; i < 5; ++i) {
            gl.glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + i));
            gl.glBindTexture(GL_TEXTURE_2D, inputs[i]);
            gl.glUniform1i(gl.glGetUniformLocation(lighting, names[i]), i);
        }
        gl.glUniformMatrix4fv(gl.glGetUniformLocation(lighting, "u_world_from_clip"), 1, GL_FALSE, glm::value_ptr(world_from_clip));
        gl.glUniform3fv(gl.glGetUniformLocation(lighting, "u_light"), 1, glm::value_ptr(light.value));
        const float size[2] = {static_cast<float>(width), static_cast<float>(height)};
        gl.glUniform2fv(gl.glGetUniformLocation(lighting, "u_size"), 1, size);
        gl.glBindVertexArray(empty_vao);
        gl.glDrawArrays(GL_TRIANGLES, 0, 3);
    };
    if (opt.offscreen.empty()) {
        run_window(*context, draw_frame);
        return 0;
    }
    draw_frame();
    gl.glBindFramebuffer(GL_FRAMEBUFFER, fbos[1]);
    write_offscreen(gl, opt);
    std::printf("%s: %dx%d, %zu triangles (%zu casters), mask from triangle ids\n", opt.offscreen.c_str(), width, height,
                grid.triangle_count(), grid.caster_count());
    return 0;
} catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
}
