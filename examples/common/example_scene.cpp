#include "example_scene.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <glm/glm.hpp>
#include <glm/gtc/type_ptr.hpp>
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

namespace {

// Vertices and triangles of an OBJ file ("v x y z", "f a b c"), placed by scale and offset.
void add_obj(ExampleScene& s, const std::string& path, float scale, glm::vec3 offset, glm::vec3 albedo) {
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

}  // namespace

ExampleScene load_example_scene(const std::string& meshes_dir) {
    ExampleScene s;
    add_obj(s, meshes_dir + "/teapot.obj", 1.0f, glm::vec3(0.0f), glm::vec3(0.85f, 0.55f, 0.32f));
    add_obj(s, meshes_dir + "/cube.obj", 1.1f, glm::vec3(2.7f, 0.5f, 0.0f), glm::vec3(0.35f, 0.55f, 0.80f));
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (std::size_t i = 0; i < s.positions.size(); i += 3) {
        lo = glm::min(lo, glm::make_vec3(&s.positions[i]));
        hi = glm::max(hi, glm::make_vec3(&s.positions[i]));
    }
    // The ground receives shadows but casts none.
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
    return s;
}

ExampleOptions parse_example_options(int argc, char** argv, const std::string& default_meshes) {
    ExampleOptions o;
    o.meshes = default_meshes;
    for (int i = 1; i < argc; i += 2) {
        const std::string a = argv[i];
        if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
        const std::string v = argv[i + 1];
        if (a == "--meshes") o.meshes = v;
        else if (a == "--offscreen") o.offscreen = v;
        else if (a == "--mask") o.mask = v;
        else if (a == "--save-grid") o.save_grid = v;
        else if (a == "--backend") o.backend = v;
        else if (a == "--size" && std::sscanf(v.c_str(), "%dx%d", &o.width, &o.height) == 2 && o.width > 0 && o.height > 0) {}
        else throw std::runtime_error("bad option " + a + " " + v + " (see the comment at the top of main.cpp)");
    }
    return o;
}

namespace {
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
}  // namespace

const char* const kSceneVertexShader = R"(#version 450 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_clip_from_world;
out vec3 v_normal;
void main() {
    v_normal = a_normal;
    gl_Position = u_clip_from_world * vec4(a_position, 1.0);
}
)";

GLuint link_program(const Gl& gl, const std::string& vertex, const std::string& fragment) {
    const GLuint program = gl.glCreateProgram();
    const GLuint vs = compile(gl, GL_VERTEX_SHADER, vertex), fs = compile(gl, GL_FRAGMENT_SHADER, fragment);
    gl.glAttachShader(program, vs);
    gl.glAttachShader(program, fs);
    gl.glLinkProgram(program);
    gl.glDeleteShader(vs);
    gl.glDeleteShader(fs);
    GLint linked = 0;
    gl.glGetProgramiv(program, GL_LINK_STATUS, &linked);
    if (!linked) {
        char log[4096];
        gl.glGetProgramInfoLog(program, sizeof log, nullptr, log);
        throw std::runtime_error(std::string("program: ") + log);
    }
    return program;
}

GLuint upload_scene(const Gl& gl, const ExampleScene& scene) {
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
    gl.glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(scene.indices.size() * 4), scene.indices.data(),
                    GL_STATIC_DRAW);
    return vao;
}

void write_png(const std::string& path, const std::vector<uint8_t>& pixels, int width, int height, int components) {
    stbi_flip_vertically_on_write(1);
    if (!stbi_write_png(path.c_str(), width, height, components, pixels.data(), width * components))
        throw std::runtime_error(path + ": cannot write");
}

ExampleContext::~ExampleContext() {
    if (window) glfwTerminate();
}

std::unique_ptr<ExampleContext> open_example_context(const ExampleOptions& o, const char* title) {
    auto c = std::make_unique<ExampleContext>();
    if (!o.offscreen.empty()) {
        c->offscreen = gridshadow::create_context({gridshadow::parse_backend(o.backend), o.width, o.height});
        c->loader = [context = c->offscreen.get()](const char* name) { return context->proc_address(name); };
        return c;
    }
    if (!glfwInit()) throw std::runtime_error("GLFW: cannot initialise (no display?); try --offscreen OUT.png");
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);  // the frame's targets have the window's size
    c->window = glfwCreateWindow(o.width, o.height, title, nullptr, nullptr);
    if (!c->window) {
        glfwTerminate();
        throw std::runtime_error("GLFW: cannot open a 4.5 core window");
    }
    glfwMakeContextCurrent(c->window);
    c->loader = glfwGetProcAddress;
    return c;
}

void run_window(const ExampleContext& context, const std::function<void()>& draw_frame) {
    while (!glfwWindowShouldClose(context.window)) {
        draw_frame();
        glfwSwapBuffers(context.window);
        glfwPollEvents();
    }
}

void write_offscreen(const Gl& gl, const ExampleOptions& o) {
    gl.glPixelStorei(GL_PACK_ALIGNMENT, 1);
    const auto pixels = static_cast<std::size_t>(o.width) * static_cast<std::size_t>(o.height);
    std::vector<uint8_t> rgba(pixels * 4), shadow(pixels);
    gl.glReadBuffer(GL_COLOR_ATTACHMENT0);
    gl.glReadPixels(0, 0, o.width, o.height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    gl.glReadBuffer(GL_COLOR_ATTACHMENT1);
    gl.glReadPixels(0, 0, o.width, o.height, GL_RED, GL_UNSIGNED_BYTE, shadow.data());
    write_png(o.offscreen, rgba, o.width, o.height, 4);
    if (!o.mask.empty()) write_png(o.mask, shadow, o.width, o.height, 1);
}
