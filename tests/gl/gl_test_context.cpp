#include "gl_test_context.hpp"

#include <memory>

namespace gridshadow::test {

GlContext& osmesa_context() {
    static const std::unique_ptr<GlContext> context = [] {
        ContextOptions options;
        options.backend = Backend::osmesa;
        options.width = 64;
        options.height = 64;
        return create_context(options);
    }();
    context->make_current();
    return *context;
}

}  // namespace gridshadow::test
