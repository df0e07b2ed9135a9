// libFuzzer target for glTF 2.0 through the import path: the bytes are written as a .glb (the
// container libFuzzer mutates best: header, chunks, JSON, binary) and imported as
// gridshadow-preprocess imports it: the independent scan, assimp, the hierarchy walk, the name
// filter, the scene with its ground, the exact grid build. Expected refusals are InputError (and
// MemoryLimitError from the build's memory plan); any other exception, a crash, a sanitizer
// report, a leak or a hang is a finding. Properties checked: every triangle kept is finite and
// within the coordinate limit, and a built grid always validates.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "error.hpp"
#include "fuzz_support.hpp"
#include "grid_builder.hpp"
#include "grid_file.hpp"
#include "memory_limit.hpp"
#include "scene.hpp"

namespace {

using namespace gridshadow;

using fuzz::finding;
using fuzz::kMemoryLimit;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const fuzz::TempFile temp(".glb");
    {
        std::ofstream out(temp.file, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
        if (!out) finding("cannot write", temp.file.string());
    }
    LoadedScene scene;
    try {
        MeshSceneOptions mo;
        mo.max_memory_bytes = kMemoryLimit;
        scene = load_scene_input(temp.file, mo);
    } catch (const InputError&) {
        return 0;
    }
    for (const Triangle& t : scene.geometry.triangles)
        for (const glm::vec3& v : t)
            if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z) || std::abs(v.x) > kMaxCoordinate ||
                std::abs(v.y) > kMaxCoordinate || std::abs(v.z) > kMaxCoordinate)
                finding("vertex kept beyond the limits", std::to_string(v.x));
    BuildOptions opt;
    opt.budget = 4;
    opt.max_memory_bytes = kMemoryLimit;
    BuildReport report;
    GridScene gs;
    gs.scene = scene.geometry;
    try {
        gs.grid = build_grid(gs.scene, opt, report);
    } catch (const MemoryLimitError&) {
        return 0;
    }
    if (const std::string why = validate_grid_scene(gs); !why.empty()) finding("invalid grid", why);
    return 0;
}
