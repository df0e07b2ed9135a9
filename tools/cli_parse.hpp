#pragma once
// Command-line parsing with the tools' error convention (cli_error.hpp): --help prints and exits 0;
// a bad option prints one line "error: ... (see --help)" and exits 1.

#include <cmath>
#include <cstdint>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <glm/vec3.hpp>

#include "cli_error.hpp"
#include "error.hpp"
#include "memory_limit.hpp"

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

/// --max-memory MiB into `mib` (default: half the physical memory), `help` saying what it caps.
inline void add_max_memory_option(CLI::App& app, std::uint64_t& mib, const std::string& help) {
    mib = default_memory_limit() / kMiB;
    app.add_option("--max-memory", mib, help + " (default: half the physical memory)")->capture_default_str();
}

/// The --max-memory value in bytes (saturating); InputError below 1 MiB.
[[nodiscard]] inline std::uint64_t max_memory_bytes(std::uint64_t mib) {
    if (mib < 1) throw InputError("--max-memory: must be at least 1 (MiB)");
    return mib > UINT64_MAX / kMiB ? UINT64_MAX : mib * kMiB;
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
