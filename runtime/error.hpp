#pragma once
#include <stdexcept>
#include <string>

namespace gridshadow {

/// A problem with user input or output (a file, an option). what() is one line, already
/// prefixed with the file it concerns: "path: reason". Tools print "error: " + what().
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace gridshadow
