#pragma once
// How the command-line tools print a failure: one line "error: FILE: reason" on stderr, exit
// status 1 (docs/errors.md). These helpers keep that true for messages built elsewhere.

#include <string>
#include <string_view>

namespace gridshadow {

/// `text` on one line: line breaks (and other control characters) become "; " / spaces, so a
/// multi-line message from a library can never spill over several lines of stderr.
[[nodiscard]] inline std::string one_line(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '\n') {
            while (!out.empty() && (out.back() == ' ' || out.back() == ':')) out.pop_back();
            if (i + 1 < text.size()) out += "; ";
        } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
            out += ' ';
        } else {
            out += c;
        }
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out;
}

}  // namespace gridshadow
