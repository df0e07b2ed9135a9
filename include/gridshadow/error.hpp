#pragma once
/// \file
/// The exceptions of the library: bad input (a file, a mesh in memory, an option), a scene too
/// large for the context's textures, a shader the driver does not build.

#include <stdexcept>
#include <string>
#include <utility>

namespace gridshadow {

/// A problem with user input or output (a file, a mesh, an option). what() is one line, already
/// prefixed with what it concerns: "path: reason" or "mesh: reason". The tools print
/// "error: " + what() and exit 1. Other GL failures (no context, an incomplete framebuffer) are
/// std::runtime_error with one line as well.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A grid too large for the GL context's texture limits, refused before anything is uploaded.
/// what() names the array and the numbers, without a file prefix: the caller knows which scene
/// it uploads.
class TextureLimitError : public InputError {
public:
    using InputError::InputError;
};

/// A shader stage that failed to compile or a program that failed to link on this driver.
/// what() is the whole message "<label>: <stage> shader failed to compile:\n<log>"; heading() is
/// its first line without the colon, log() the compiler's log with locations as file:line.
class ShaderBuildError : public std::runtime_error {
public:
    ShaderBuildError(std::string heading, std::string log)
        : std::runtime_error(heading + ":\n" + (log.empty() ? "(no log)" : log)),
          heading_(std::move(heading)), log_(std::move(log)) {}
    [[nodiscard]] const std::string& heading() const { return heading_; }
    [[nodiscard]] const std::string& log() const { return log_; }

private:
    std::string heading_, log_;
};

}  // namespace gridshadow
