#pragma once
// Filling the library's private GL function table (the prefixed glad, glad_private.cmake) from a
// caller's loader, for code running in a context the library did not make (GpuGrid).

#include <gridshadow/proc_address.hpp>

namespace gridshadow {

/// Loads every entry point through `get_proc_address` for the context current now; the next
/// GlContext::make_current() reloads its own. Throws std::runtime_error with one line where the
/// loader gives no glGetString or the context is older than `min_version` (major * 10 + minor).
void load_gl_entry_points(const GetProcAddress& get_proc_address, int min_version);

}  // namespace gridshadow
