#pragma once
/// \file
/// The caller's GL loader as the library takes it. Component `gridshadow::runtime`; depends on
/// nothing else of the library, so the GL layer and the renderers above it share one spelling.

#include <functional>

namespace gridshadow {

/// A GL entry point, type-erased as loaders hand them out.
using GlProc = void (*)();
/// The caller's loader: glfwGetProcAddress, eglGetProcAddress, SDL_GL_GetProcAddress, or a
/// lambda. The library keeps its own, private function table filled from it (its glad symbols
/// are prefixed, so an application's own glad never collides with it).
using GetProcAddress = std::function<GlProc(const char* name)>;

}  // namespace gridshadow
