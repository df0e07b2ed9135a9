#include "gl_functions.hpp"

#include <stdexcept>
#include <string>

Gl::Gl(const gridshadow::GetProcAddress& get) {
#define EMBED_GL_LOAD(type, name)                                                          \
    name = reinterpret_cast<type>(get(#name));                                             \
    if (name == nullptr) throw std::runtime_error(std::string("GL function missing: ") + #name);
    EMBED_GL_FUNCTIONS(EMBED_GL_LOAD)
#undef EMBED_GL_LOAD
}
