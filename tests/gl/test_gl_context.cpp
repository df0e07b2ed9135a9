#include <glad/gl.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>

#include "framebuffer.hpp"
#include "gl_check.hpp"
#include "gl_context.hpp"
#include "gl_test_context.hpp"

namespace gridshadow {
namespace {

/// Unsets an environment variable for one scope and restores it afterwards, so tests that
/// pretend to have no display do not change the environment of the ones after them.
class ScopedUnsetenv {
public:
    explicit ScopedUnsetenv(const char* name) : name_(name) {
        if (const char* value = std::getenv(name)) saved_ = value;
        ::unsetenv(name);
    }
    ScopedUnsetenv(const ScopedUnsetenv&) = delete;
    ScopedUnsetenv& operator=(const ScopedUnsetenv&) = delete;
    ~ScopedUnsetenv() {
        if (saved_) ::setenv(name_, saved_->c_str(), 1);
    }

private:
    const char* name_;
    std::optional<std::string> saved_;
};

/// Draws nothing, clears a 4x4 R32UI attachment to `value` and reads one texel back: proves the
/// context and its glad table work, not just that creation returned.
std::uint32_t clear_and_read(std::uint32_t value) {
    const Framebuffer framebuffer(4, 4, {GL_R32UI}, false);
    framebuffer.clear_color(0, glm::uvec4(value, 0, 0, 0));
    return framebuffer.read_color<std::uint32_t>(0).at(5);
}

TEST(Backend, ParsesNamesAndRejectsOthers) {
    EXPECT_EQ(parse_backend("osmesa"), Backend::osmesa);
    EXPECT_EQ(parse_backend("egl"), Backend::egl);
    EXPECT_EQ(parse_backend("glfw"), Backend::glfw);
    for (const Backend backend : {Backend::osmesa, Backend::egl, Backend::glfw})
        EXPECT_EQ(parse_backend(std::string(backend_name(backend))), backend);
    try {
        (void)parse_backend("OSMesa");
        FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("OSMesa"), std::string::npos) << message;
        for (const char* valid : {"osmesa", "egl", "glfw"})
            EXPECT_NE(message.find(valid), std::string::npos) << message;
    }
}

TEST(OsmesaContext, IsCore4xAndDescribesItself) {
    GlContext& context = test::osmesa_context();
    EXPECT_EQ(context.backend(), Backend::osmesa);
    EXPECT_EQ(context.window(), nullptr);
    EXPECT_GE(context.gl_version(), 40) << context.description();
    GLint profile = 0;
    glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
    EXPECT_NE(profile & GL_CONTEXT_CORE_PROFILE_BIT, 0);
    const std::string description = context.description();
    EXPECT_NE(description.find(reinterpret_cast<const char*>(glGetString(GL_RENDERER))),
              std::string::npos)
        << description;
    EXPECT_NE(description.find("Core Profile"), std::string::npos) << description;
    EXPECT_EQ(description.find('\n'), std::string::npos);
    EXPECT_EQ(clear_and_read(0xdeadbeefu), 0xdeadbeefu);
    EXPECT_NO_THROW(gl_check("after OSMesa smoke test"));
    std::printf("OSMesa: %s\n", description.c_str());
}

TEST(GlCheck, NamesTheErrorAndDrainsIt) {
    test::osmesa_context();
    EXPECT_NO_THROW(gl_check("clean state"));
    glEnable(0xffff);  // not a capability: GL_INVALID_ENUM
    try {
        gl_check("enable bogus cap");
        FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "enable bogus cap: GL_INVALID_ENUM");
    }
    EXPECT_NO_THROW(gl_check("drained"));
    EXPECT_EQ(gl_error_name(0x1234), "GL error 0x1234");
}

TEST(GlCheck, DebugOutputInstallsOnCoreContexts) {
    test::osmesa_context();
    EXPECT_TRUE(install_gl_debug_output());
    EXPECT_TRUE(glIsEnabled(GL_DEBUG_OUTPUT));
    // Keep the shared context quiet for the tests after this one.
    glDisable(GL_DEBUG_OUTPUT);
    EXPECT_NO_THROW(gl_check("debug output"));
}

TEST(OsmesaContext, RejectsNonPositiveSize) {
    ContextOptions options;
    options.width = 0;
    EXPECT_THROW((void)create_context(options), std::invalid_argument);
}

TEST(EglContext, CreatesHeadlessContextWhereAvailable) {
    std::string why;
    if (!backend_available(Backend::egl, &why)) GTEST_SKIP() << "EGL unavailable: " << why;
    ContextOptions options;
    options.backend = Backend::egl;
    const auto context = create_context(options);
    EXPECT_EQ(context->backend(), Backend::egl);
    EXPECT_GE(context->gl_version(), 33) << context->description();
    EXPECT_EQ(clear_and_read(0x01020304u), 0x01020304u);
    std::printf("EGL: %s\n", context->description().c_str());
}

TEST(EglContext, UnavailableReasonIsOneLine) {
    std::string why;
    if (backend_available(Backend::egl, &why)) GTEST_SKIP() << "EGL is available here";
    EXPECT_FALSE(why.empty());
    EXPECT_EQ(why.rfind("EGL: ", 0), 0u) << why;
    EXPECT_EQ(why.find('\n'), std::string::npos) << why;
}

// OSMesa and EGL hand out different entry points; switching must re-point glad's table.
TEST(Contexts, SwitchBetweenBackends) {
    std::string why;
    if (!backend_available(Backend::egl, &why)) GTEST_SKIP() << "EGL unavailable: " << why;
    ContextOptions options;
    options.backend = Backend::egl;
    const auto egl = create_context(options);
    EXPECT_EQ(clear_and_read(11), 11u);
    test::osmesa_context();
    EXPECT_EQ(clear_and_read(22), 22u);
    egl->make_current();
    EXPECT_EQ(clear_and_read(33), 33u);
    test::osmesa_context();
    EXPECT_EQ(clear_and_read(44), 44u);
}

TEST(OsmesaContext, BackendAvailableRestoresCurrentContext) {
    test::osmesa_context();
    const Framebuffer framebuffer(4, 4, {GL_R32UI}, false);
    EXPECT_TRUE(backend_available(Backend::osmesa));
    // The framebuffer belongs to the shared context: usable only if that is current again.
    framebuffer.clear_color(0, glm::uvec4(77, 0, 0, 0));
    EXPECT_EQ(framebuffer.read_color<std::uint32_t>(0).at(0), 77u);
}

TEST(GlfwContext, WithoutDisplayThrowsOneLineNamingDisplay) {
    const ScopedUnsetenv no_display("DISPLAY");
    const ScopedUnsetenv no_wayland("WAYLAND_DISPLAY");
    ContextOptions options;
    options.backend = Backend::glfw;
    options.visible = false;
    try {
        (void)create_context(options);
        FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("DISPLAY"), std::string::npos) << message;
        EXPECT_EQ(message.rfind("GLFW: ", 0), 0u) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
    std::string why;
    EXPECT_FALSE(backend_available(Backend::glfw, &why));
    EXPECT_NE(why.find("DISPLAY"), std::string::npos) << why;
}

// Runs only under a display (e.g. xvfb-run); the shared machines have none.
TEST(GlfwContext, OpensHiddenWindowWithDisplay) {
    const char* display = std::getenv("DISPLAY");
    if (display == nullptr || *display == '\0') GTEST_SKIP() << "DISPLAY is not set";
    ContextOptions options;
    options.backend = Backend::glfw;
    options.visible = false;
    options.width = 32;
    options.height = 16;
    const auto context = create_context(options);
    EXPECT_NE(context->window(), nullptr);
    EXPECT_GE(context->gl_version(), 33) << context->description();
    EXPECT_EQ(clear_and_read(55), 55u);
    std::printf("GLFW: %s\n", context->description().c_str());
}

}  // namespace
}  // namespace gridshadow
