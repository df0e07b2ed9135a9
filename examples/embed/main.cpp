// gridshadow-embed: ray-traced shadows in a renderer that is not gridshadow's. It owns its window
// (GLFW) or offscreen context, its GL loader, its meshes, its shaders and its Blinn-Phong shading;
// gridshadow only builds the grid, uploads it and hands out the GLSL its fragment shader calls
// gs_shadow() from. docs/api.md walks through the same steps.
//
//   gridshadow-embed [--meshes DIR] [--size WxH]                      a window
//   gridshadow-embed --offscreen OUT.png [--backend osmesa|egl] [--mask MASK.png] [--save-grid G.gsg]

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <glm/glm.hpp>
#include <glm/gtc/type_ptr.hpp>
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

#include <gridshadow/gridshadow.hpp>

#include "gl_functions.hpp"

namespace {

// The application's scene: meshes in one vertex and index buffer, drawn one draw call each.
struct Draw {
    unsigned first_triangle, triangles;
    glm::vec3 albedo;
};
struct Scene {
    std::vector<float> positions, normals;
    std::vector<uint32_t> indices;
    std::vector<uint8_t> casters;
    std::vector<Draw> draws;
};

// Vertices and triangles of an OBJ file ("v x y z", "f a b c"), placed by scale and offset.
void add_obj(Scene& s, const std::string& path, float scale, glm::vec3 offset, glm::vec3 albedo) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot open");
    const auto base = static_cast<uint32_t>(s.positions.size() / 3);
    Draw d{static_cast<unsigned>(s.indices.size() / 3), 0, albedo};
    for (std::string line; std::getline(in, line);) {
        std::istringstream l(line);
        std::string tag;
        l >> tag;
        if (tag == "v") {
            glm::vec3 v;
            l >> v.x >> v.y >> v.z;
            v = v * scale + offset;
            s.positions.insert(s.positions.end(), {v.x, v.y, v.z});
        } else if (tag == "f") {
            uint32_t a, b, c;
            if (!(l >> a >> b >> c)) throw std::runtime_error(path + ": only plain triangle faces are read");
            s.indices.insert(s.indices.end(), {base + a - 1, base + b - 1, base + c - 1});
            ++d.triangles;
        }
    }
    s.casters.resize(s.indices.size() / 3, 1);
    s.draws.push_back(d);
}

// A ground that receives shadows but casts none, and area-weighted vertex normals for shading.
void finish(Scene& s) {
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (std::size_t i = 0; i < s.positions.size(); i += 3) {
        lo = glm::min(lo, glm::vec3(s.positions[i], s.positions[i + 1], s.positions[i + 2]));
        hi = glm::max(hi, glm::vec3(s.positions[i], s.positions[i + 1], s.positions[i + 2]));
    }
    const glm::vec3 c = 0.5f * (lo + hi);
    const float r = 1.5f * glm::length(hi - lo), z = lo.z - 0.01f;
    const auto base = static_cast<uint32_t>(s.positions.size() / 3);
    s.positions.insert(s.positions.end(), {c.x - r, c.y - r, z, c.x + r, c.y - r, z, c.x + r, c.y + r, z, c.x - r, c.y + r, z});
    s.draws.push_back({static_cast<unsigned>(s.indices.size() / 3), 2, glm::vec3(0.78f, 0.80f, 0.83f)});
    s.indices.insert(s.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    s.casters.insert(s.casters.end(), {0, 0});
    s.normals.assign(s.positions.size(), 0.0f);
    auto vertex = [&](uint32_t i) { return glm::make_vec3(&s.positions[3 * i]); };
    for (std::size_t t = 0; t < s.indices.size(); t += 3) {
        const glm::vec3 n = glm::cross(vertex(s.indices[t + 1]) - vertex(s.indices[t]), vertex(s.indices[t + 2]) - vertex(s.indices[t]));
        for (int k = 0; k < 3; ++k)
            for (int a = 0; a < 3; ++a) s.normals[3 * s.indices[t + k] + a] += n[a];
    }
}

const char* kVertex = R"(#version 450 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_clip_from_world;
out vec3 v_normal;
void main() {
    v_normal = a_normal;
    gl_Position = u_clip_from_world * vec4(a_position, 1.0);
}
)";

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

GLuint compile(const Gl& gl, GLenum stage, const std::string& text) {
    const GLuint s = gl.glCreateShader(stage);
    const char* src = text.c_str();
    gl.glShaderSource(s, 1, &src, nullptr);
    gl.glCompileShader(s);
    GLint ok = 0;
    gl.glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[4096];
        gl.glGetShaderInfoLog(s, sizeof log, nullptr, log);
        throw std::runtime_error(std::string("shader: ") + log);
    }
    return s;
}

void write_png(const std::string& path, std::vector<uint8_t> px, int w, int h, int comps) {
    stbi_flip_vertically_on_write(1);
    if (!stbi_write_png(path.c_str(), w, h, comps, px.data(), w * comps)) throw std::runtime_error(path + ": cannot write");
}

}  // namespace

int main(int argc, char** argv) try {
    std::string meshes = GRIDSHADOW_EMBED_MESHES, offscreen, mask, save_grid, backend = "osmesa";
    int width = 800, height = 600;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string a = argv[i], v = argv[i + 1];
        if (a == "--meshes") meshes = v;
        else if (a == "--offscreen") offscreen = v;
        else if (a == "--mask") mask = v;
        else if (a == "--save-grid") save_grid = v;
        else if (a == "--backend") backend = v;
        else if (a == "--size" && std::sscanf(v.c_str(), "%dx%d", &width, &height) == 2) {}
        else throw std::runtime_error("unknown option " + a + " (see the comment at the top of main.cpp)");
    }
    Scene scene;
    add_obj(scene, meshes + "/teapot.obj", 1.0f, glm::vec3(0.0f), glm::vec3(0.85f, 0.55f, 0.32f));
    add_obj(scene, meshes + "/cube.obj", 1.1f, glm::vec3(2.7f, 0.5f, 0.0f), glm::vec3(0.35f, 0.55f, 0.80f));
    finish(scene);
    // 1. The grid, from the application's own buffers: triangle i of `indices` has id i.
    const gridshadow::ShadowGrid grid = gridshadow::build_shadow_grid({scene.positions, scene.indices, scene.casters});
    if (!save_grid.empty()) grid.save(save_grid);

    // 2. A context and the application's own GL loader.
    std::unique_ptr<gridshadow::GlContext> context;
    GLFWwindow* window = nullptr;
    gridshadow::GetProcAddress loader;
    if (!offscreen.empty()) {
        context = gridshadow::create_context({gridshadow::parse_backend(backend), width, height});
        loader = [&](const char* name) { return context->proc_address(name); };
    } else {
        if (!glfwInit()) throw std::runtime_error("GLFW: cannot initialise (no display?); try --offscreen OUT.png");
        glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
        glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
        glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
        window = glfwCreateWindow(width, height, "gridshadow-embed", nullptr, nullptr);
        if (!window) throw std::runtime_error("GLFW: cannot open a 4.5 core window");
        glfwMakeContextCurrent(window);
        loader = [](const char* name) { return reinterpret_cast<gridshadow::GlProc>(glfwGetProcAddress(name)); };
    }
    const Gl gl(loader);

    // 3. The grid on the GPU, and the include in the application's own fragment shader.
    const gridshadow::GpuGrid gpu(grid, loader, {.first_texture_unit = 4});
    const GLuint program = gl.glCreateProgram();
    gl.glAttachShader(program, compile(gl, GL_VERTEX_SHADER, kVertex));
    gl.glAttachShader(program, compile(gl, GL_FRAGMENT_SHADER, "#version 450 core\n" + gpu.glsl() + kFragment));
    gl.glLinkProgram(program);
    GLint linked = 0;
    gl.glGetProgramiv(program, GL_LINK_STATUS, &linked);
    if (!linked) throw std::runtime_error("program does not link");

    GLuint vao, buffers[3];
    gl.glGenVertexArrays(1, &vao);
    gl.glBindVertexArray(vao);
    gl.glGenBuffers(3, buffers);
    for (int a = 0; a < 2; ++a) {
        const std::vector<float>& data = a == 0 ? scene.positions : scene.normals;
        gl.glBindBuffer(GL_ARRAY_BUFFER, buffers[a]);
        gl.glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * 4), data.data(), GL_STATIC_DRAW);
        gl.glVertexAttribPointer(static_cast<GLuint>(a), 3, GL_FLOAT, GL_FALSE, 0, nullptr);
        gl.glEnableVertexAttribArray(static_cast<GLuint>(a));
    }
    gl.glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[2]);
    gl.glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(scene.indices.size() * 4), scene.indices.data(), GL_STATIC_DRAW);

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
        while (!glfwWindowShouldClose(window)) {
            glfwGetFramebufferSize(window, &width, &height);
            draw_frame();
            glfwSwapBuffers(window);
            glfwPollEvents();
        }
        glfwTerminate();
        return 0;
    }
    draw_frame();
    gl.glPixelStorei(GL_PACK_ALIGNMENT, 1);
    std::vector<uint8_t> rgba(static_cast<std::size_t>(width) * height * 4), shadow(static_cast<std::size_t>(width) * height);
    gl.glReadBuffer(GL_COLOR_ATTACHMENT0);
    gl.glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    gl.glReadBuffer(GL_COLOR_ATTACHMENT1);
    gl.glReadPixels(0, 0, width, height, GL_RED, GL_UNSIGNED_BYTE, shadow.data());
    write_png(offscreen, rgba, width, height, 4);
    if (!mask.empty()) write_png(mask, shadow, width, height, 1);
    std::printf("%s: %dx%d, %zu triangles (%zu casters), %zu bytes of grid textures\n", offscreen.c_str(), width, height,
                grid.triangle_count(), grid.caster_count(), gpu.gpu_bytes());
    return 0;
} catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
}
