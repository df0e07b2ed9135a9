#pragma once
// Tests of the public API from a caller's side: one offscreen context per suite, and the
// getProcAddress a caller would hand the library.
#include <gtest/gtest.h>

#include <memory>

#include <gridshadow/gl_context.hpp>
#include <gridshadow/gpu_grid.hpp>

namespace gridshadow::test {

class CallerContext : public ::testing::Test {
protected:
    static void SetUpTestSuite() { context_ = create_context({}); }
    static void TearDownTestSuite() { context_.reset(); }
    static GetProcAddress loader() {
        return [](const char* name) { return context_->proc_address(name); };
    }
    static inline std::unique_ptr<GlContext> context_;
};

}  // namespace gridshadow::test
