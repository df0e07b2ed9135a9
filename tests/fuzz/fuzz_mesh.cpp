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
#include "memory_limit.hpp"
#include "mesh_scan.hpp"
#include "scene.hpp"

#define GRIDSHADOW_STRINGIFY2(x) #x
#define GRIDSHADOW_STRINGIFY(x) GRIDSHADOW_STRINGIFY2(x)

namespace {

using namespace gridshadow;

constexpr MeshFormat kFormat = MeshFormat::GRIDSHADOW_FUZZ_FORMAT;
constexpr const char* kExtension = "." GRIDSHADOW_STRINGIFY(GRIDSHADOW_FUZZ_FORMAT);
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
    fuzz::check_grid_build(scene.geometry);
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
    temp.write(bytes);
    run_file(temp.file);
    return 0;
}
