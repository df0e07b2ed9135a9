#pragma once
// The resume passes (loop_cap.hpp): where a driver's loop cap cut a walk, a full-screen pass of
// the tracing shader built with GS_RESUME_PASS continues it from the state the cut pass stored
// for the pixel (an RGBA32UI image written only where a walk was cut), as a fresh invocation
// with a fresh count. Only cut pixels run it: the tracing pass counts its cuts in an atomic
// counter, and only where there are any does a cheap mark pass (resume_mark.frag: answer code 3)
// raise the cut pixels' stencil before each resume pass. llvmpipe skips a group of 8 pixels whose
// early stencil test fails, but runs the whole shader for a group that discards at its first line
// (a resume pass discarding every pixel costs as much as the tracing pass; measured:
// docs/performance.md).

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

#include "grid.hpp"
#include "shader_program.hpp"

namespace gridshadow {

class Framebuffer;
struct PackedScene;

/// Texture units of the answer-code attachment (u_code_in) and the cost attachment (u_cost_in):
/// above the G-buffer's, the shadow map's and the scene's units.
inline constexpr int kResumeTextureUnit = 10;
/// Image unit of the resume state (u_resume_state); binding of the cut counter's buffer.
inline constexpr int kResumeImageUnit = 0;
inline constexpr int kCutCounterBinding = 0;
/// The answer code of a pixel or segment whose walk was cut and not (yet) finished.
inline constexpr unsigned kCodeUnfinished = 3;

/// How the tracing programs of a packed scene treat cut walks: the resume passes a frame may draw
/// (0: none, and the shaders carry no resume code) and the #define (and #extension) lines that
/// say so, to append to the scene's defines.
/// Why a context of GL version `gl_version` (major * 10 + minor) cannot draw a grid whose walks
/// need `passes_needed` resume passes for the driver's loop cap of `loop_cap` iterations; empty
/// when it can (no pass needed, or GL 4.5).
[[nodiscard]] std::string resume_refusal(int passes_needed, int loop_cap, int gl_version);

/// For every program of a frame that traces: binds u_resume_state to its image unit.
void set_resume_uniforms(const ShaderProgram& program);

class ResumePasses {
public:
    ResumePasses() = default;
    /// `resume`: the tracing program with GS_RESUME_PASS; `mark`: resume_mark.frag, reading
    /// attachment `code` (the answers, R8UI); with counters the resume pass reads attachment
    /// `cost` at the pixel it writes (GL 4.5 section 9.3.1, after a texture barrier).
    /// `max_passes` 0: inactive.
    ResumePasses(ShaderProgram resume, ShaderProgram mark, std::size_t code, std::optional<std::size_t> cost,
                 int max_passes);
    ResumePasses(ResumePasses&&) noexcept;
    ResumePasses& operator=(ResumePasses&&) noexcept;
    ~ResumePasses();

    /// The resume and mark programs for tracing stage `main` (e.g. "shade.frag") built with
    /// `defines` (the walk variant's among them: walk_variant.hpp), shaders from `shader_dir` or
    /// the embedded ones; inactive where `max_passes` (WalkVariant::max_resume_passes) is 0.
    static ResumePasses build(const std::string& label, const std::string& main, const std::string& defines,
                              const std::optional<std::filesystem::path>& shader_dir, std::size_t code,
                              std::optional<std::size_t> cost, int max_passes);

    [[nodiscard]] bool active() const { return max_passes_ > 0; }
    [[nodiscard]] int max_passes() const { return max_passes_; }
    /// The resume program, for the tracing pass's uniforms.
    [[nodiscard]] const ShaderProgram& program() const { return resume_; }
    /// Before the tracing pass into `target`: zeroes and binds the cut counter, binds the
    /// resume state (made at the target's size).
    void before_trace(const Framebuffer& target);
    /// After the tracing pass into `target` (bound, with a stencil buffer; `traced_marked`: its
    /// traced pixels have stencil 1 and the others 0, as the pre-pass leaves them; else every
    /// pixel was traced): nothing if no walk was cut, else rounds of a mark pass and a resume
    /// pass until no pixel is cut, at most max_passes. Leaves the stencil test as the pre-pass
    /// left it (on, passing stencil 1), or off. Returns the resume passes drawn.
    int draw(const Framebuffer& target, bool traced_marked) const;
    /// Pixels the last draw() left cut (answer code 3) when it ran out of passes; 0 otherwise.
    [[nodiscard]] unsigned unfinished() const { return unfinished_; }

private:
    void release() noexcept;
    /// One mark pass over the pixels of stencil `stencil`: the cut ones (code 3) pass, raised to
    /// stencil + 1 when `raise`; returns `query`'s result for `query_target` (any or all samples).
    unsigned mark(int stencil, bool raise, unsigned query_target, unsigned query) const;

    ShaderProgram resume_, mark_;
    std::size_t code_ = 0;
    std::optional<std::size_t> cost_;
    int max_passes_ = 0;
    unsigned counter_ = 0;  // GL buffer of one atomic counter
    unsigned query_ = 0;
    unsigned count_query_ = 0;  // GL_SAMPLES_PASSED: the pixels left cut
    mutable unsigned unfinished_ = 0;
    unsigned state_ = 0;    // RGBA32UI texture, state_width_ x state_height_
    int state_width_ = 0, state_height_ = 0;
};

}  // namespace gridshadow
