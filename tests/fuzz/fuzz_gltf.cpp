// libFuzzer target for glTF 2.0 through the import path: the bytes are written as a .glb (the
// container libFuzzer mutates best: header, chunks, JSON, binary) and imported as
// gridshadow-preprocess imports it: the independent scan, assimp, the hierarchy walk, the name
// filter, the scene with its ground, the exact grid build. Expected refusals are InputError (and
// MemoryLimitError from the build's memory plan); any other exception, a crash, a sanitizer
// report, a leak or a hang is a finding. Properties checked: every triangle kept is finite and
// within the coordinate limit, a built grid always validates and reads back.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "error.hpp"
#include "fuzz_support.hpp"
#include "memory_limit.hpp"
#include "scene.hpp"

namespace {

using namespace gridshadow;

using fuzz::finding;
using fuzz::kMemoryLimit;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const fuzz::TempFile temp(".glb");
    temp.write(std::string_view(reinterpret_cast<const char*>(data), size));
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
    fuzz::check_grid_build(scene.geometry);
    return 0;
}
