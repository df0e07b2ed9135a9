#pragma once
#include <glad/gl.h>

#include <string>

namespace gridshadow {

/// "GL_INVALID_ENUM" etc. for a glGetError() code; "GL error 0x...." for unknown codes.
[[nodiscard]] std::string gl_error_name(GLenum error);

/// Drains glGetError() and, if any error was pending, throws std::runtime_error
/// "<what>: GL_INVALID_OPERATION[, ...]". Call after a group of GL calls that must succeed;
/// `what` names the group ("upload cell texture").
void gl_check(const char* what);

/// Routes KHR_debug messages of medium and high severity to stderr, synchronously so the
/// failing call is on the stack in a debugger. Returns false (and does nothing) if the
/// context has neither GL 4.3 nor KHR_debug. Drivers only guarantee messages in debug contexts;
/// Mesa reports them anyway.
bool install_gl_debug_output();

}  // namespace gridshadow
