#pragma once
#include "gl_context.hpp"

namespace gridshadow::test {

/// One OSMesa context shared by the tests of this binary (creating one costs ~50 ms), made
/// current before it is returned.
GlContext& osmesa_context();

}  // namespace gridshadow::test
