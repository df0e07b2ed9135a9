#pragma once
// Internal to gridshadow_gl: one factory per backend, each in its own translation unit so the
// platform headers (GL/osmesa.h, EGL, GLFW) never meet glad's gl.h.
#include <memory>

#include "gl_context.hpp"

namespace gridshadow::detail {

/// OSMesa 4.5 core (falling back to 3.3 core) rendering into a width x height RGBA buffer.
[[nodiscard]] std::unique_ptr<GlContext> create_osmesa_context(const ContextOptions& options);
/// Headless EGL: device platform, then Mesa surfaceless, then the default display.
[[nodiscard]] std::unique_ptr<GlContext> create_egl_context(const ContextOptions& options);
/// A GLFW window with a core context.
[[nodiscard]] std::unique_ptr<GlContext> create_glfw_context(const ContextOptions& options);

}  // namespace gridshadow::detail
