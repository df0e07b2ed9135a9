#pragma once
// GlContext is public (<gridshadow/gl_context.hpp>); the library's own code includes it from here.
#include <gridshadow/gl_context.hpp>
