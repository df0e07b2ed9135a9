// OSMesa: Mesa's software rasterizer (llvmpipe) without any window system. The default backend,
// since it runs on every machine the project builds on. Mesa 22 gives 4.5 core; 4.6 fails
// (docs/design.md §8).
#include <GL/osmesa.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "context_backends.hpp"

namespace gridshadow::detail {
namespace {

class OsmesaContext final : public GlContext {
public:
    explicit OsmesaContext(const ContextOptions& options)
        : GlContext(Backend::osmesa), width_(options.width), height_(options.height) {
        // Newest first; OSMesa returns a context of at least the requested version.
        static constexpr int versions[][2] = {{4, 5}, {4, 3}, {4, 1}, {3, 3}};
        for (const auto& version : versions) {
            const int attributes[] = {OSMESA_FORMAT,
                                      OSMESA_RGBA,
                                      OSMESA_DEPTH_BITS,
                                      24,
                                      OSMESA_STENCIL_BITS,
                                      8,
                                      OSMESA_PROFILE,
                                      OSMESA_CORE_PROFILE,
                                      OSMESA_CONTEXT_MAJOR_VERSION,
                                      version[0],
                                      OSMESA_CONTEXT_MINOR_VERSION,
                                      version[1],
                                      0};
            context_ = OSMesaCreateContextAttribs(attributes, nullptr);
            if (context_ != nullptr) break;
        }
        if (context_ == nullptr)
            throw std::runtime_error(
                "OSMesa: cannot create a core context (tried 4.5 down to 3.3)");
        // The default framebuffer is this buffer. Rendering normally goes into our own FBOs,
        // but a full-size buffer keeps glViewport's default and default-framebuffer reads sane.
        buffer_.resize(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 4);
        try {
            finish_setup("OSMesa", "OSMesa");
        } catch (...) {
            destroy();
            throw;
        }
    }

    ~OsmesaContext() override { destroy(); }

    Proc proc_address(const char* name) const override {
        return reinterpret_cast<Proc>(OSMesaGetProcAddress(name));
    }

protected:
    void bind_native() override {
        if (OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_) == 0)
            throw std::runtime_error("OSMesaMakeCurrent failed");
    }

private:
    void destroy() noexcept {
        forget_current();
        if (context_ != nullptr) {
            if (OSMesaGetCurrentContext() == context_)
                OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
            OSMesaDestroyContext(context_);
            context_ = nullptr;
        }
    }

    int width_;
    int height_;
    OSMesaContext context_ = nullptr;
    std::vector<std::uint8_t> buffer_;
};

}  // namespace

std::unique_ptr<GlContext> create_osmesa_context(const ContextOptions& options) {
    return std::make_unique<OsmesaContext>(options);
}

}  // namespace gridshadow::detail
