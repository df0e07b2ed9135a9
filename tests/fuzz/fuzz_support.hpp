#pragma once
// What the file-based fuzz targets share: how a finding aborts, the per-process temporary file
// the bytes are written to, the memory plan, and the grid build every accepted scene goes through.

#include <stdlib.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "error.hpp"
#include "grid_builder.hpp"
#include "grid_file.hpp"
#include "memory_limit.hpp"

namespace gridshadow::fuzz {

/// Far above what libFuzzer's inputs can need, far below its 2 GiB RSS limit.
inline constexpr std::uint64_t kMemoryLimit = 256 * kMiB;

/// A property broken: one line on stderr, then abort (libFuzzer keeps the input).
[[noreturn]] inline void finding(const char* what, const std::string& detail) {
    std::fprintf(stderr, "FINDING: %s: %s\n", what, detail.c_str());
    std::abort();
}

/// One temporary directory per process, removed at exit, holding "input" + `extension`.
struct TempFile {
    std::filesystem::path dir, file;
    explicit TempFile(const std::string& extension) {
        std::string templ = (std::filesystem::temp_directory_path() / "gridshadow-fuzz-XXXXXX").string();
        if (::mkdtemp(templ.data()) == nullptr) finding("mkdtemp", templ);
        dir = templ;
        file = dir / ("input" + extension);
    }
    ~TempFile() {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
    }
    /// Replaces the file's bytes with `bytes`.
    void write(std::string_view bytes) const {
        std::ofstream out(file, std::ios::binary | std::ios::trunc);
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        if (!out) finding("cannot write", file.string());
    }
    TempFile(const TempFile&) = delete;
    TempFile& operator=(const TempFile&) = delete;
};

/// The exact grid of an accepted scene at a small budget (so that sub-grids get built), as
/// gridshadow-preprocess builds it: the grid must validate and survive a .gsg round trip. A build
/// over the memory plan is an expected refusal.
inline void check_grid_build(const SceneGeometry& scene) {
    BuildOptions opt;
    opt.budget = 4;
    opt.max_memory_bytes = kMemoryLimit;
    BuildReport report;
    GridScene gs;
    gs.scene = scene;
    try {
        gs.grid = build_grid(gs.scene, opt, report);
    } catch (const MemoryLimitError&) {
        return;
    }
    if (const std::string why = validate_grid_scene(gs); !why.empty()) finding("invalid grid", why);
    const auto bytes = serialize_grid_scene(gs);
    try {
        (void)parse_grid_scene(bytes, "roundtrip.gsg");
    } catch (const InputError& e) {
        finding("round trip refused", e.what());
    }
}

}  // namespace gridshadow::fuzz
