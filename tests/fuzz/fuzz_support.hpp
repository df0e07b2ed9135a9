#pragma once
// What the file-based fuzz targets share: how a finding aborts, the per-process temporary file
// the bytes are written to, and the memory plan.

#include <stdlib.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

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
    TempFile(const TempFile&) = delete;
    TempFile& operator=(const TempFile&) = delete;
};

}  // namespace gridshadow::fuzz
