// own_glad MESH: the application loads its own glad (default names), gridshadow its private,
// prefixed one from the same context; both tables work in one process, and gridshadow's include
// compiles in a shader the application makes through its own table.
#include <glad/gl.h>

#include <cstdio>

#include <gridshadow/gridshadow.hpp>

int main(int argc, char** argv) try {
    if (argc != 2) return 2;
    const auto context = gridshadow::create_context({});
    const gridshadow::GetProcAddress loader = [&](const char* name) { return context->proc_address(name); };
    if (!gladLoadGLUserPtr([](void* user, const char* name) {
            return reinterpret_cast<GLADapiproc>((*static_cast<const gridshadow::GetProcAddress*>(user))(name));
        }, const_cast<gridshadow::GetProcAddress*>(&loader)))
        throw std::runtime_error("the application's glad did not load");
    const gridshadow::ShadowGrid grid = gridshadow::build_shadow_grid(argv[1]);
    const gridshadow::GpuGrid gpu(grid, loader, {.first_texture_unit = 3});
    const std::string fs = "#version 450 core\n" + gpu.glsl() +
                           "out vec4 o; void main() { o = vec4(gs_occluded(vec3(0.0), vec3(0.0, 0.0, 1.0), 1.0, -1) ? 1.0 : 0.0); }\n";
    const GLuint shader = glCreateShader(GL_FRAGMENT_SHADER);  // the application's table
    const char* src = fs.c_str();
    glShaderSource(shader, 1, &src, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    GLint bound = 0;
    glActiveTexture(GL_TEXTURE3);
    glBindTexture(GL_TEXTURE_2D, 0);
    glGetIntegerv(GL_ACTIVE_TEXTURE, &bound);
    std::printf("the application's glad %s, the include %s in the application's shader\n",
                GLAD_GL_VERSION_4_5 ? "loaded (4.5)" : "without 4.5", ok ? "compiles" : "does not compile");
    return GLAD_GL_VERSION_4_5 && ok && bound == GL_TEXTURE3 ? 0 : 1;
} catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
}
