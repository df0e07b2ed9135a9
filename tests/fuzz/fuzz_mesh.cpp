// libFuzzer target for one mesh format (GRIDSHADOW_FUZZ_FORMAT: obj, off, ply or stl).
//
// The bytes go through the scan in memory first (cheap: most inputs stop there). When the scan
// accepts them, the whole preprocess path runs on a temporary file with the format's extension,
// as gridshadow-preprocess runs it: load_mesh (OpenMesh included), the scene with its ground, the
// exact grid build, and a .gsg round trip. Expected refusals are InputError (and MemoryLimitError
// from the build's memory plan); any other exception, a crash, a sanitizer report, a leak or a
// hang is a finding. Properties checked: a built grid always validates and reads back.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "error.hpp"
#include "fuzz_support.hpp"
#include "grid_builder.hpp"
#include "grid_file.hpp"
#include "memory_limit.hpp"
#include "mesh_scan.hpp"
#include "scene.hpp"

#define GRIDSHADOW_STRINGIFY2(x) #x
#define GRIDSHADOW_STRINGIFY(x) GRIDSHADOW_STRINGIFY2(x)

namespace {

using namespace gridshadow;

constexpr MeshFormat kFormat = MeshFormat::GRIDSHADOW_FUZZ_FORMAT;
constexpr const char* kExtension = "." GRIDSHADOW_STRINGIFY(GRIDSHADOW_FUZZ_FORMAT);
using fuzz::finding;
using fuzz::kMemoryLimit;

void run_file(const std::filesystem::path& path) {
    LoadedScene scene;
    try {
        MeshSceneOptions mo;
        mo.max_memory_bytes = kMemoryLimit;
        scene = load_scene_input(path, mo);
    } catch (const InputError&) {
        return;
    }
    BuildOptions opt;
    opt.budget = 4;  // small, so that sub-grids get built
    opt.max_memory_bytes = kMemoryLimit;
    BuildReport report;
    GridScene gs;
    gs.scene = scene.geometry;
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

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const fuzz::TempFile temp(kExtension);
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    try {
        (void)scan_mesh_data(bytes, temp.file.string(), kFormat);
    } catch (const InputError&) {
        return 0;
    }
    {
        std::ofstream out(temp.file, std::ios::binary | std::ios::trunc);
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        if (!out) finding("cannot write", temp.file.string());
    }
    run_file(temp.file);
    return 0;
}
