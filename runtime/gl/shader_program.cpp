#include "shader_program.hpp"

#include <charconv>
#include <optional>
#include <regex>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>
#include <glm/gtc/type_ptr.hpp>

namespace gridshadow {
namespace {

void append_line_terminated(std::string& out, std::string_view text) {
    out += text;
    if (!text.empty() && text.back() != '\n') out += '\n';
}

/// Offset just past the `#version` line of `text`, and that line's 1-based number.
std::pair<std::size_t, int> find_version_line(std::string_view text) {
    std::size_t line_start = 0;
    int line = 1;
    while (line_start < text.size()) {
        std::size_t line_end = text.find('\n', line_start);
        if (line_end == std::string_view::npos) line_end = text.size();
        std::string_view content = text.substr(line_start, line_end - line_start);
        const std::size_t first = content.find_first_not_of(" \t\r");
        if (first != std::string_view::npos) {
            content.remove_prefix(first);
            if (content.starts_with('#')) {
                content.remove_prefix(1);
                const std::size_t word = content.find_first_not_of(" \t");
                if (word != std::string_view::npos && content.substr(word).starts_with("version"))
                    return {line_end, line};
            }
        }
        line_start = line_end + 1;
        ++line;
    }
    return {std::string_view::npos, 0};
}

std::optional<long> parse_number(std::string_view text) {
    long value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc{} || end != text.data() + text.size()) return std::nullopt;
    return value;
}

/// "name:line" for a reported source-string number and line (see shader_line_stride).
std::string location(std::string_view source, std::string_view line,
                     std::span<const std::string> names) {
    const std::optional<long> reported_source = parse_number(source);
    const std::optional<long> reported_line = parse_number(line);
    if (!reported_source || !reported_line) return fmt::format("{}:{}", source, line);
    long index = *reported_source;
    long local_line = *reported_line;
    if (*reported_line >= shader_line_stride) {
        index = *reported_line / shader_line_stride;
        local_line = *reported_line % shader_line_stride;
    }
    if (index >= 0 && static_cast<std::size_t>(index) < names.size())
        return fmt::format("{}:{}", names[static_cast<std::size_t>(index)], local_line);
    return fmt::format("<source {}>:{}", index, local_line);
}

std::size_t count_lines(std::string_view text) {
    std::size_t lines = 0;
    for (const char c : text) lines += c == '\n';
    return lines + (!text.empty() && text.back() != '\n');
}

const char* stage_name(GLenum stage) {
    switch (stage) {
        case GL_VERTEX_SHADER: return "vertex";
        case GL_FRAGMENT_SHADER: return "fragment";
        case GL_COMPUTE_SHADER: return "compute";
        default: return "unknown";
    }
}

std::string shader_log(GLuint shader) {
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(length > 0 ? length : 0), '\0');
    if (length > 0) glGetShaderInfoLog(shader, length, nullptr, log.data());
    while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
    return log;
}

std::string program_log(GLuint program) {
    GLint length = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(length > 0 ? length : 0), '\0');
    if (length > 0) glGetProgramInfoLog(program, length, nullptr, log.data());
    while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
    return log;
}

/// Compiles one stage; throws with the log mapped to file:line.
GLuint compile_stage(GLenum stage, std::span<const ShaderSource> sources, std::string_view defines,
                     const std::string& label) {
    const AssembledShader assembled = assemble_shader(sources, defines);
    const GLuint shader = glCreateShader(stage);
    if (shader == 0)
        throw std::runtime_error(
            fmt::format("{}: cannot create a {} shader", label, stage_name(stage)));
    const char* text = assembled.text.c_str();
    const auto length = static_cast<GLint>(assembled.text.size());
    glShaderSource(shader, 1, &text, &length);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        const std::string log = map_shader_log(shader_log(shader), assembled.source_names);
        glDeleteShader(shader);
        throw ShaderBuildError(fmt::format("{}: {} shader failed to compile", label, stage_name(stage)),
                               log);
    }
    return shader;
}

}  // namespace

AssembledShader assemble_shader(std::span<const ShaderSource> sources, std::string_view defines) {
    if (sources.empty()) throw std::invalid_argument("a shader stage needs at least one source");
    const std::string_view first = sources[0].text;
    const auto [version_end, version_line] = find_version_line(first);
    if (version_end == std::string_view::npos)
        throw std::invalid_argument(
            fmt::format("{}: no #version line (the first source of a stage must have one)",
                        sources[0].name));

    for (const ShaderSource& source : sources)
        if (count_lines(source.text) >= static_cast<std::size_t>(shader_line_stride))
            throw std::invalid_argument(fmt::format("{}: {} lines or more are not supported",
                                                    source.name, shader_line_stride));
    if (count_lines(defines) >= static_cast<std::size_t>(shader_line_stride))
        throw std::invalid_argument("shader defines: too many lines");

    // Source S is numbered from S * stride + 1: see shader_line_stride.
    auto line_directive = [](std::size_t source) {
        return fmt::format("#line {} {}\n", static_cast<long>(source) * shader_line_stride + 1,
                           source);
    };
    AssembledShader out;
    for (const ShaderSource& source : sources) out.source_names.push_back(source.name);
    // Source-string 0 is where the compiler starts counting, so the first source keeps its
    // own lines up to #version without any directive in front (nothing may precede #version).
    append_line_terminated(out.text, first.substr(0, version_end));
    if (!defines.empty()) {
        out.text += line_directive(sources.size());
        out.source_names.emplace_back("<defines>");
        append_line_terminated(out.text, defines);
    }
    // GLSL >= 3.30: the line after `#line N S` is line N of string S.
    out.text += fmt::format("#line {} 0\n", version_line + 1);
    if (version_end < first.size()) append_line_terminated(out.text, first.substr(version_end + 1));
    for (std::size_t i = 1; i < sources.size(); ++i) {
        out.text += line_directive(i);
        append_line_terminated(out.text, sources[i].text);
    }
    return out;
}

std::string map_shader_log(std::string_view log, std::span<const std::string> source_names) {
    // Mesa: "0:12(5): error: ..."; NVIDIA: "0(12) : error C1008: ..."; AMD/Intel (Windows):
    // "ERROR: 0:12: ...".
    static const std::regex mesa(R"(^(\d+):(\d+)\((\d+)\): (.*)$)");
    static const std::regex nvidia(R"(^(\d+)\((\d+)\) : (.*)$)");
    static const std::regex khronos(R"(^(ERROR|WARNING): (\d+):(\d+): (.*)$)");
    std::string out;
    std::size_t start = 0;
    while (start <= log.size()) {
        std::size_t end = log.find('\n', start);
        if (end == std::string_view::npos) end = log.size();
        const std::string line(log.substr(start, end - start));
        std::smatch m;
        if (std::regex_match(line, m, mesa))
            out += fmt::format("{}:{}: {}", location(m.str(1), m.str(2), source_names), m.str(3),
                               m.str(4));
        else if (std::regex_match(line, m, nvidia))
            out += fmt::format("{}: {}", location(m.str(1), m.str(2), source_names), m.str(3));
        else if (std::regex_match(line, m, khronos))
            out += fmt::format("{}: {}: {}", m.str(1), location(m.str(2), m.str(3), source_names),
                               m.str(4));
        else
            out += line;
        if (end == log.size()) break;
        out += '\n';
        start = end + 1;
    }
    return out;
}

ShaderProgram::ShaderProgram(const ProgramSources& sources) {
    const bool graphics = !sources.vertex.empty() || !sources.fragment.empty();
    if (graphics == !sources.compute.empty())
        throw std::invalid_argument(fmt::format(
            "{}: a program is vertex + fragment or compute alone", sources.label));
    if (graphics && (sources.vertex.empty() || sources.fragment.empty()))
        throw std::invalid_argument(
            fmt::format("{}: needs both a vertex and a fragment stage", sources.label));

    std::vector<GLuint> shaders;
    auto delete_shaders = [&] {
        for (const GLuint shader : shaders) glDeleteShader(shader);
    };
    try {
        if (graphics) {
            shaders.push_back(
                compile_stage(GL_VERTEX_SHADER, sources.vertex, sources.defines, sources.label));
            shaders.push_back(compile_stage(GL_FRAGMENT_SHADER, sources.fragment, sources.defines,
                                            sources.label));
        } else {
            shaders.push_back(
                compile_stage(GL_COMPUTE_SHADER, sources.compute, sources.defines, sources.label));
        }
    } catch (...) {
        delete_shaders();
        throw;
    }
    id_ = glCreateProgram();
    for (const GLuint shader : shaders) glAttachShader(id_, shader);
    glLinkProgram(id_);
    // Shaders are only needed until link; the program keeps its own copy.
    for (const GLuint shader : shaders) glDetachShader(id_, shader);
    delete_shaders();
    GLint ok = GL_FALSE;
    glGetProgramiv(id_, GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
        const std::string log = program_log(id_);
        glDeleteProgram(id_);
        id_ = 0;
        throw ShaderBuildError(fmt::format("{}: program failed to link", sources.label), log);
    }
}

ShaderProgram::ShaderProgram(ShaderProgram&& other) noexcept
    : id_(std::exchange(other.id_, 0)), locations_(std::move(other.locations_)) {}

ShaderProgram& ShaderProgram::operator=(ShaderProgram&& other) noexcept {
    if (this != &other) {
        if (id_ != 0) glDeleteProgram(id_);
        id_ = std::exchange(other.id_, 0);
        locations_ = std::move(other.locations_);
    }
    return *this;
}

ShaderProgram::~ShaderProgram() {
    if (id_ != 0) glDeleteProgram(id_);
}

void ShaderProgram::use() const { glUseProgram(id_); }

GLint ShaderProgram::uniform_location(const std::string& name) const {
    const auto it = locations_.find(name);
    if (it != locations_.end()) return it->second;
    const GLint location = glGetUniformLocation(id_, name.c_str());
    locations_.emplace(name, location);
    return location;
}

void ShaderProgram::set(const std::string& name, int value) const {
    use();
    glUniform1i(uniform_location(name), value);
}
void ShaderProgram::set(const std::string& name, unsigned value) const {
    use();
    glUniform1ui(uniform_location(name), value);
}
void ShaderProgram::set(const std::string& name, float value) const {
    use();
    glUniform1f(uniform_location(name), value);
}
void ShaderProgram::set(const std::string& name, const glm::vec2& value) const {
    use();
    glUniform2fv(uniform_location(name), 1, glm::value_ptr(value));
}
void ShaderProgram::set(const std::string& name, const glm::vec3& value) const {
    use();
    glUniform3fv(uniform_location(name), 1, glm::value_ptr(value));
}
void ShaderProgram::set(const std::string& name, const glm::vec4& value) const {
    use();
    glUniform4fv(uniform_location(name), 1, glm::value_ptr(value));
}
void ShaderProgram::set(const std::string& name, const glm::ivec2& value) const {
    use();
    glUniform2iv(uniform_location(name), 1, glm::value_ptr(value));
}
void ShaderProgram::set(const std::string& name, const glm::ivec3& value) const {
    use();
    glUniform3iv(uniform_location(name), 1, glm::value_ptr(value));
}
void ShaderProgram::set(const std::string& name, const glm::ivec4& value) const {
    use();
    glUniform4iv(uniform_location(name), 1, glm::value_ptr(value));
}
void ShaderProgram::set(const std::string& name, const glm::uvec2& value) const {
    use();
    glUniform2uiv(uniform_location(name), 1, glm::value_ptr(value));
}
void ShaderProgram::set(const std::string& name, const glm::uvec3& value) const {
    use();
    glUniform3uiv(uniform_location(name), 1, glm::value_ptr(value));
}
void ShaderProgram::set(const std::string& name, const glm::uvec4& value) const {
    use();
    glUniform4uiv(uniform_location(name), 1, glm::value_ptr(value));
}
void ShaderProgram::set(const std::string& name, const glm::mat3& value) const {
    use();
    glUniformMatrix3fv(uniform_location(name), 1, GL_FALSE, glm::value_ptr(value));
}
void ShaderProgram::set(const std::string& name, const glm::mat4& value) const {
    use();
    glUniformMatrix4fv(uniform_location(name), 1, GL_FALSE, glm::value_ptr(value));
}

}  // namespace gridshadow
