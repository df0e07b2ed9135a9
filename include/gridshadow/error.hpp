#pragma once
/// \file
/// The one exception type for bad input: a file, a mesh in memory, an option.

#include <stdexcept>
#include <string>

namespace gridshadow {

/// A problem with user input or output (a file, a mesh, an option). what() is one line, already
/// prefixed with what it concerns: "path: reason" or "mesh: reason". The tools print
/// "error: " + what() and exit 1. GL failures (no context, a shader that does not compile on
/// the driver) are std::runtime_error with one line as well.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace gridshadow
