#pragma once
// Command-line parsing with the tools' error convention (cli_error.hpp): --help prints and exits 0;
// a bad option prints one line "error: ... (see --help)" and exits 1.

#include <cmath>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <glm/vec3.hpp>

#include "cli_error.hpp"
#include "error.hpp"

namespace gridshadow {

/// Parses argv into `app`. Returns the exit status when the program should stop now, nothing
/// when it should go on.
[[nodiscard]] inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e);
        std::cerr << "error: " << one_line(e.what()) << " (see --help)\n";
        return 1;
    }
    return std::nullopt;
}

/// "x,y,z" of finite numbers; otherwise InputError "OPTION: 'TEXT' is not x,y,z".
[[nodiscard]] inline glm::vec3 parse_vec3(const std::string& s, const char* option) {
    glm::vec3 v;
    char c1 = 0, c2 = 0;
    std::istringstream in(s);
    if (!(in >> v.x >> c1 >> v.y >> c2 >> v.z) || c1 != ',' || c2 != ',' || !in.eof() ||
        !std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
        throw InputError(fmt::format("{}: '{}' is not x,y,z", option, s));
    return v;
}

}  // namespace gridshadow
