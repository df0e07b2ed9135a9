#pragma once
#include <glad/gl.h>

#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <glm/glm.hpp>

#include <gridshadow/error.hpp>  // ShaderBuildError

namespace gridshadow {

/// One piece of GLSL with the name it is reported under in error messages (usually its file
/// name, e.g. "traverse.glsl").
struct ShaderSource {
    std::string name;
    std::string text;
};

/// Line numbers of source S start at S * shader_line_stride + 1 in the assembled text. The
/// source-string number of `#line N S` alone is not enough: Mesa 22 reports source 0 for
/// errors in multi-token expressions (bison's default location rule drops it), while line
/// numbers survive everywhere. So a line number >= the stride names its source by itself.
inline constexpr long shader_line_stride = 100000;

/// One stage's text as handed to the compiler, and the names behind its GLSL source-string
/// numbers: `#line S*stride+1 S` directives before each piece make the driver report
/// source-string S and line S*stride + n for line n of source_names[S].
struct AssembledShader {
    std::string text;
    std::vector<std::string> source_names;
};

/// Concatenates `sources` into one stage. The first source must contain the `#version` line
/// (only comments and blank lines may precede it); `defines` (whole lines, e.g.
/// "#define GS_FINE_LEVEL 1\n") is inserted right after it and reported as "<defines>".
/// Throws std::invalid_argument if `sources` is empty, the first has no `#version`, or a
/// piece has shader_line_stride lines or more.
[[nodiscard]] AssembledShader assemble_shader(std::span<const ShaderSource> sources,
                                              std::string_view defines);

/// Rewrites a compile log so locations name the original files: Mesa's "1:100012(5): error:
/// ..." becomes "traverse.glsl:12:5: error: ...", NVIDIA's "1(100012) : error C1008: ..."
/// becomes "traverse.glsl:12: error C1008: ..." and AMD/Intel's "ERROR: 1:100012: ..." becomes
/// "ERROR: traverse.glsl:12: ..." (for source_names[1] == "traverse.glsl"). A line number of
/// at least shader_line_stride decides the source over the reported source number (see
/// above). Other lines pass through unchanged.
[[nodiscard]] std::string map_shader_log(std::string_view log,
                                         std::span<const std::string> source_names);

/// The stages of one program: vertex + fragment, or compute alone.
struct ProgramSources {
    /// Names the program in error messages, e.g. "shadow".
    std::string label;
    std::vector<ShaderSource> vertex;
    std::vector<ShaderSource> fragment;
    std::vector<ShaderSource> compute;
    /// `#define` lines injected after `#version` in every stage, so C++-side constants reach
    /// the shaders without a second copy (docs/design.md §5).
    std::string defines;
};


/// A linked GL program. Move-only; deletes the program with it. Requires a current context.
class ShaderProgram {
public:
    ShaderProgram() = default;
    /// Compiles and links. Throws ShaderBuildError "<label>: <stage> shader failed to
    /// compile:\n<log with file:line>" (or "failed to link") on failure, with no GL objects left.
    explicit ShaderProgram(const ProgramSources& sources);
    ShaderProgram(ShaderProgram&& other) noexcept;
    ShaderProgram& operator=(ShaderProgram&& other) noexcept;
    ShaderProgram(const ShaderProgram&) = delete;
    ShaderProgram& operator=(const ShaderProgram&) = delete;
    ~ShaderProgram();

    /// GL program name; 0 for a default-constructed program.
    [[nodiscard]] GLuint id() const { return id_; }
    /// glUseProgram.
    void use() const;
    /// Location of uniform `name`, or -1 if the program has none (declared but unused uniforms
    /// are removed by the compiler, so -1 is not an error by itself).
    [[nodiscard]] GLint uniform_location(const std::string& name) const;

    // Setters bind the program (glUseProgram) and ignore uniforms the program does not have.
    void set(const std::string& name, int value) const;
    void set(const std::string& name, unsigned value) const;
    void set(const std::string& name, float value) const;
    void set(const std::string& name, const glm::vec2& value) const;
    void set(const std::string& name, const glm::vec3& value) const;
    void set(const std::string& name, const glm::vec4& value) const;
    void set(const std::string& name, const glm::ivec2& value) const;
    void set(const std::string& name, const glm::ivec3& value) const;
    void set(const std::string& name, const glm::ivec4& value) const;
    void set(const std::string& name, const glm::uvec2& value) const;
    void set(const std::string& name, const glm::uvec3& value) const;
    void set(const std::string& name, const glm::uvec4& value) const;
    void set(const std::string& name, const glm::mat3& value) const;
    void set(const std::string& name, const glm::mat4& value) const;

private:
    GLuint id_ = 0;
    mutable std::unordered_map<std::string, GLint> locations_;
};

}  // namespace gridshadow
