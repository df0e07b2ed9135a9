#include "mesh_loader.hpp"

#include <fmt/format.h>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <algorithm>
#include <cmath>
#include <exception>
#include <mutex>
#include <new>
#include <string>
#include <string_view>

#include "degenerate.hpp"
#include "error.hpp"
#include "mesh_scan.hpp"

namespace gridshadow {
namespace {

// A PolyMesh, not a TriMesh: TriMesh adds a polygon's fan triangles one by one, and when one of
// them is non-manifold it silently loses that triangle (or, if it was the last, adds the whole
// polygon a second time). PolyMesh adds a non-manifold polygon whole on duplicated vertices; the
// loader then fans it out exactly as TriMesh would, (v0, vi, vi+1).
using Mesh = OpenMesh::PolyMesh_ArrayKernelT<>;

// OpenMesh's readers are singletons with per-file state and its log streams are global.
std::mutex openmesh_mutex;

class QuietOpenMesh {
  public:
    QuietOpenMesh()
        : err_(omerr().is_enabled()), log_(omlog().is_enabled()), out_(omout().is_enabled()) {
        omerr().disable();
        omlog().disable();
        omout().disable();
    }
    ~QuietOpenMesh() {
        if (err_) omerr().enable();
        if (log_) omlog().enable();
        if (out_) omout().enable();
    }
    QuietOpenMesh(const QuietOpenMesh&) = delete;
    QuietOpenMesh& operator=(const QuietOpenMesh&) = delete;

  private:
    bool err_, log_, out_;
};

[[noreturn]] void fail(const std::filesystem::path& path, std::string_view reason) {
    throw InputError(fmt::format("{}: {}", path.string(), reason));
}

void read_with_openmesh(const std::filesystem::path& path, Mesh& mesh) {
    const std::lock_guard lock(openmesh_mutex);
    const QuietOpenMesh quiet;
    bool ok = false;
    try {
        ok = OpenMesh::IO::read_mesh(mesh, path.string());
    } catch (const std::bad_alloc&) {
        fail(path, "out of memory while OpenMesh read the file");
    } catch (const std::exception& e) {
        std::string what = e.what();
        std::replace(what.begin(), what.end(), '\n', ' ');  // messages are one line
        fail(path, fmt::format("OpenMesh failed: {}", what));
    } catch (...) {
        fail(path, "OpenMesh failed with an unknown exception");
    }
    if (!ok) fail(path, "OpenMesh could not read the file");
}

}  // namespace

LoadedMesh load_mesh(const std::filesystem::path& path, std::uint64_t max_memory_bytes) {
    const auto format = mesh_format_from_extension(path);
    if (!format)
        fail(path, fmt::format("unknown mesh format '{}' (supported: .obj, .off, .ply, .stl)",
                               path.extension().string()));
    // The scan holds the whole file: refuse one larger than the limit before reading it.
    std::error_code ec;
    if (const std::uintmax_t size = std::filesystem::file_size(path, ec);
        !ec && std::filesystem::is_regular_file(path, ec) && size > max_memory_bytes)
        fail(path, memory_limit_message("reading the file", size, max_memory_bytes));
    const MeshScan scan = scan_mesh(path, *format);
    if (scan.triangles == 0) fail(path, "no triangles");
    // Counts the file cannot hold were refused by the scan; these are real triangles.
    if (scan.triangles > max_memory_bytes / kLoadBytesPerTriangle)
        fail(path, memory_limit_message(
                       "loading the mesh",
                       static_cast<std::uint64_t>(scan.triangles) * kLoadBytesPerTriangle,
                       max_memory_bytes, fmt::format(" ({} triangles)", scan.triangles)));

    Mesh mesh;
    read_with_openmesh(path, mesh);

    // OpenMesh drops exactly the repeated-index triangles; any other difference is a misread.
    const std::size_t expected_faces = scan.faces - scan.repeated_index_triangles;
    const std::size_t expected = scan.triangles - scan.repeated_index_triangles;
    std::size_t loaded = 0;
    for (const auto f : mesh.faces()) loaded += f.valence() - 2;
    if (loaded != expected || mesh.n_faces() != expected_faces) {
        const std::string repeated =
            scan.repeated_index_triangles == 0
                ? std::string()
                : fmt::format(" (not counting {} with a repeated vertex index)",
                              scan.repeated_index_triangles);
        const std::string faces = loaded != expected ? std::string()
                                                     : fmt::format(", in {} faces instead of {}",
                                                                   mesh.n_faces(), expected_faces);
        fail(path, fmt::format("OpenMesh loaded {} triangles but the file holds {}{}{}", loaded,
                               expected, repeated, faces));
    }
    for (const auto v : mesh.vertices()) {
        const auto& p = mesh.point(v);
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
            fail(path, fmt::format("vertex {} has a non-finite coordinate ({}, {}, {})", v.idx(),
                                   p[0], p[1], p[2]));
    }

    LoadedMesh out;
    out.triangles.reserve(expected);
    std::vector<glm::vec3> corners;
    for (const auto f : mesh.faces()) {
        corners.clear();
        for (const auto v : f.vertices()) {
            const auto& p = mesh.point(v);
            corners.emplace_back(p[0], p[1], p[2]);
        }
        for (std::size_t i = 1; i + 1 < corners.size(); ++i)
            out.triangles.push_back({corners[0], corners[i], corners[i + 1]});
    }
    out.triangles_in = scan.triangles;
    out.degenerate_removed = scan.repeated_index_triangles + remove_degenerate(out.triangles);
    if (out.triangles.empty())
        fail(path, fmt::format("all {} triangles are degenerate", scan.triangles));
    return out;
}

}  // namespace gridshadow
