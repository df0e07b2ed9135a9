#pragma once
#include "gl_context.hpp"

namespace gridshadow::test {

/// One OSMesa context shared by the tests of this binary (creating one per test would cost more
/// than most tests), made current before it is returned.
GlContext& osmesa_context();

}  // namespace gridshadow::test
