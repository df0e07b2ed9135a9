#pragma once
// The resume passes (loop_cap.hpp): where a driver's loop cap cut a walk, a full-screen pass of
// the tracing shader built with GS_RESUME_PASS continues it from the state the cut pass left in
// its resume attachment, as a fresh invocation with a fresh count. Only cut pixels run it: the
// tracing pass counts its cuts in an atomic counter, and only where there are any does a cheap
// mark pass (resume_mark.frag) raise the cut pixels' stencil before each resume pass. llvmpipe
// skips a group of 8 pixels whose early stencil test fails, but runs the whole shader for a
// group that discards at its first line (measured on the teapot: a resume pass discarding every
// pixel cost as much as the tracing pass, 47-50 -> 90-99 ms; a mark pass every frame 5 ms).

#include <cstddef>
#include <optional>
#include <string>

#include "shader_program.hpp"

namespace gridshadow {

class Framebuffer;

/// Texture unit of the resume attachment (u_resume_in); the cost attachment (u_cost_in) takes
/// the next. Above the G-buffer's, the shadow map's and the scene's units.
inline constexpr int kResumeTextureUnit = 10;
/// Binding of the atomic counter buffer the tracing pass counts its cut walks in.
inline constexpr int kCutCounterBinding = 0;

/// The #define (and #extension) lines that make a tracing shader resumable; with
/// `emulate_loop_cap` > 0 the walk also stops itself after that many iterations per pixel.
[[nodiscard]] std::string resumable_defines(int emulate_loop_cap);

class ResumePasses {
public:
    ResumePasses() = default;
    /// `resume`: the tracing program with GS_RESUME_PASS; `mark`: resume_mark.frag; they read
    /// attachment `state` and, with counters, `cost` at the pixel they write (GL 4.5 section
    /// 9.3.1, after a texture barrier). `max_passes` 0: inactive.
    ResumePasses(ShaderProgram resume, ShaderProgram mark, std::size_t state, std::optional<std::size_t> cost,
                 int max_passes);
    ResumePasses(ResumePasses&&) noexcept;
    ResumePasses& operator=(ResumePasses&&) noexcept;
    ~ResumePasses();

    [[nodiscard]] bool active() const { return max_passes_ > 0; }
    [[nodiscard]] int max_passes() const { return max_passes_; }
    /// The resume program, for the tracing pass's uniforms.
    [[nodiscard]] const ShaderProgram& program() const { return resume_; }
    /// Before the tracing pass: zeroes and binds the cut counter.
    void before_trace() const;
    /// After the tracing pass into `target` (bound, with a stencil buffer; `traced_marked`: its
    /// traced pixels have stencil 1 and the others 0, as the pre-pass leaves them; else every
    /// pixel was traced): nothing if no walk was cut, else rounds of a mark pass and a resume
    /// pass until no pixel is cut, at most max_passes. Leaves the stencil test as the pre-pass
    /// left it (on, passing stencil 1), or off. Returns the resume passes drawn; 0 also where the
    /// context has no texture barrier (GL < 4.5: cut walks keep their "unfinished" answer).
    int draw(const Framebuffer& target, bool traced_marked) const;

private:
    void release() noexcept;

    ShaderProgram resume_, mark_;
    std::size_t state_ = 0;
    std::optional<std::size_t> cost_;
    int max_passes_ = 0;
    unsigned counter_ = 0;  // GL buffer of one atomic counter
    unsigned query_ = 0;
};

}  // namespace gridshadow
