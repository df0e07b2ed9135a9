#pragma once
// How the command-line tools print a failure: one line "error: FILE: reason" on stderr, exit
// status 1 (docs/errors.md). These helpers keep that true for messages built elsewhere.

#include <exception>
#include <iostream>
#include <string>
#include <string_view>

#include "error.hpp"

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

/// Runs a tool's work and reports what it throws in that one line: an InputError names its file
/// or option itself, anything else (a library's exception, bad_alloc) is charged to `subject`,
/// the input the work was on. Returns work()'s exit status, or 1 after the error line.
template <class Work>
int report_errors(const std::string& subject, Work&& work) {
    try {
        return work();
    } catch (const InputError& e) {
        std::cerr << "error: " << one_line(e.what()) << "\n";
    } catch (const std::exception& e) {
        std::cerr << "error: " << subject << ": " << one_line(e.what()) << "\n";
    }
    return 1;
}

}  // namespace gridshadow
