#pragma once
// The options every tool that reads a mesh or scene file takes, defined once: --up and
// --no-ground (gridshadow-preprocess, gridshadow-render, gridshadow-view).

#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <gridshadow/build.hpp>
#include <gridshadow/error.hpp>

namespace gridshadow {

struct ImportFlags {
    std::string up = "auto";
    bool no_ground = false;
};

inline void add_import_options(CLI::App& app, ImportFlags& flags) {
    app.add_option("--up", flags.up,
                   "Up axis of a mesh or scene file: y, z or auto (y for glTF and assimp's formats, z otherwise)")
        ->capture_default_str();
    app.add_flag("--no-ground", flags.no_ground, "Do not add a ground plane under a mesh or scene file");
}

/// The FileSettings the flags ask for; InputError "--up: 'x' is not y, z or auto".
[[nodiscard]] inline FileSettings file_settings(const ImportFlags& flags) {
    FileSettings s;
    if (flags.up == "y" || flags.up == "Y") s.y_up = true;
    else if (flags.up == "z" || flags.up == "Z") s.y_up = false;
    else if (flags.up != "auto") throw InputError(fmt::format("--up: '{}' is not y, z or auto", flags.up));
    s.ground = !flags.no_ground;
    return s;
}

}  // namespace gridshadow
