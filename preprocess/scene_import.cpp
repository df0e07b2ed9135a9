#include "scene_import.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <new>
#include <set>

#include <assimp/Importer.hpp>
#include <assimp/ProgressHandler.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vector_relational.hpp>
#include <assimp/material.h>

#include "degenerate.hpp"
#include "error.hpp"
#include "gltf_scan.hpp"
#include "memory_limit.hpp"
#include "mesh_scan.hpp"

namespace gridshadow {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& reason) {
    throw InputError(fmt::format("{}: {}", path.string(), reason));
}

// A material's base colour: glTF's baseColorFactor, else the diffuse colour, else the default.
glm::vec3 material_color(const aiScene* scene, const aiMesh* mesh) {
    if (mesh->mMaterialIndex >= scene->mNumMaterials) return kDefaultAlbedo;
    const aiMaterial* m = scene->mMaterials[mesh->mMaterialIndex];
    aiColor4D c;
    if (m->Get(AI_MATKEY_BASE_COLOR, c) != AI_SUCCESS && m->Get(AI_MATKEY_COLOR_DIFFUSE, c) != AI_SUCCESS) return kDefaultAlbedo;
    const glm::vec3 rgb(c.r, c.g, c.b);
    if (!std::isfinite(rgb.r) || !std::isfinite(rgb.g) || !std::isfinite(rgb.b)) return kDefaultAlbedo;
    return glm::clamp(rgb, glm::vec3(0.0f), glm::vec3(1.0f));
}

glm::dmat4 to_glm(const aiMatrix4x4& m) {
    // assimp's matrices are row-major (a1..a4 the first row), GLM's column-major.
    return glm::dmat4(m.a1, m.b1, m.c1, m.d1, m.a2, m.b2, m.c2, m.d2, m.a3, m.b3, m.c3, m.d3, m.a4, m.b4, m.c4, m.d4);
}

// A name list's entries that the file's nodes and meshes used, to name the ones it did not.
class NameFilter {
public:
    NameFilter(const std::filesystem::path& path, const CasterNames& names) : path_(path), names_(names) {
        if (!names.casters.empty() && !names.receivers.empty())
            fail(path, "give \"casters\" or \"receivers\", not both");
    }
    // The caster flag below a node or mesh called `name`, given the flag above it.
    bool apply(const std::string& name, bool above) {
        if (contains(names_.casters, name)) return true;
        if (contains(names_.receivers, name)) return false;
        return above;
    }
    [[nodiscard]] bool default_flag() const { return names_.casters.empty(); }
    void check_all_used() const {
        for (const auto* list : {&names_.casters, &names_.receivers})
            for (const std::string& n : *list)
                if (!used_.count(n))
                    fail(path_, fmt::format("{}: no node or mesh is named '{}'",
                                            list == &names_.casters ? "casters" : "receivers", n));
    }

private:
    bool contains(const std::vector<std::string>& list, const std::string& name) {
        if (std::find(list.begin(), list.end(), name) == list.end()) return false;
        used_.insert(name);
        return true;
    }
    std::filesystem::path path_;
    const CasterNames& names_;
    std::set<std::string> used_;
};

// assimp's read, as the middle part of the import's progress: 0.1 .. 0.7.
class ReadProgress : public Assimp::ProgressHandler {
public:
    explicit ReadProgress(const std::function<void(double)>& report) : report_(report) {}
    bool Update(float percentage) override {
        if (report_ && percentage >= 0.0f) report_(0.1 + 0.6 * std::min(1.0, static_cast<double>(percentage)));
        return true;  // never cancel
    }

private:
    const std::function<void(double)>& report_;
};

// assimp's importers keep per-call state; one import at a time.
std::mutex assimp_mutex;

const aiScene* read_with_assimp(Assimp::Importer& importer, const std::filesystem::path& path) {
    // Triangulate polygons, split meshes by primitive type (so points and lines can be counted
    // and skipped), and let assimp check its own output (indices within their mesh, ...).
    const unsigned flags = aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_ValidateDataStructure;
    try {
        const aiScene* scene = importer.ReadFile(path.string(), flags);
        if (!scene) {
            std::string why = importer.GetErrorString();
            std::replace(why.begin(), why.end(), '\n', ' ');
            fail(path, fmt::format("assimp could not read the file: {}", why.empty() ? "no reason given" : why));
        }
        if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) fail(path, "assimp read the file only in part (incomplete scene)");
        if (!scene->mRootNode) fail(path, "assimp read no node hierarchy");
        return scene;
    } catch (const InputError&) {
        throw;
    } catch (const std::bad_alloc&) {
        fail(path, "out of memory while assimp read the file");
    } catch (const std::exception& e) {
        std::string what = e.what();
        std::replace(what.begin(), what.end(), '\n', ' ');
        fail(path, fmt::format("assimp failed: {}", what));
    }
}

}  // namespace

bool is_assimp_path(const std::filesystem::path& path) {
    if (mesh_format_from_extension(path)) return false;  // OpenMesh's, with its own scan
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext.empty() || ext == ".json" || ext == ".gsg") return false;
    const Assimp::Importer importer;
    return importer.IsExtensionSupported(ext);
}

ImportedScene import_scene_file(const std::filesystem::path& path, std::uint64_t max_memory_bytes,
                                const CasterNames& names, const std::function<void(double)>& progress) {
    const auto report = [&](double f) {
        if (progress) progress(f);
    };
    ImportedScene out;
    std::error_code ec;
    const std::uint64_t file_bytes = std::filesystem::file_size(path, ec);
    if (ec) fail(path, fmt::format("cannot open the file ({})", ec.message()));
    std::optional<GltfScan> scan;
    if (is_gltf_path(path)) scan = scan_gltf(path, max_memory_bytes);
    // Other formats have no scan of their own: assimp's copy is bounded by the file's size.
    else if (file_bytes > max_memory_bytes / 8)
        fail(path, memory_limit_message("importing the file", file_bytes * 8, max_memory_bytes));

    report(0.1);
    const std::lock_guard lock(assimp_mutex);
    Assimp::Importer importer;
    importer.SetProgressHandler(new ReadProgress(progress));  // the importer owns and deletes it
    const aiScene* scene = read_with_assimp(importer, path);
    report(0.7);
    std::size_t faces_total = 0, faces_done = 0;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) faces_total += scene->mMeshes[m]->mNumFaces;
    NameFilter filter(path, names);
    out.counts.meshes = scene->mNumMeshes;
    std::vector<std::size_t> placements(scene->mNumMeshes, 0);

    struct Visit {
        const aiNode* node;
        glm::dmat4 world;
        bool cast;
        int depth;
    };
    std::vector<Visit> stack{{scene->mRootNode, glm::dmat4(1.0), filter.default_flag(), 0}};
    while (!stack.empty()) {
        const Visit v = stack.back();
        stack.pop_back();
        if (v.depth > kMaxGltfDepth + 2)  // glTF's scan bounds its depth; assimp adds a root or two
            fail(path, fmt::format("the node hierarchy is deeper than {} levels", kMaxGltfDepth));
        ++out.counts.nodes;
        const glm::dmat4 world = v.world * to_glm(v.node->mTransformation);
        const bool cast = filter.apply(v.node->mName.C_Str(), v.cast);
        for (unsigned k = 0; k < v.node->mNumMeshes; ++k) {
            const unsigned index = v.node->mMeshes[k];
            if (index >= scene->mNumMeshes) fail(path, fmt::format("a node names mesh {} of {}", index, scene->mNumMeshes));
            const aiMesh* mesh = scene->mMeshes[index];
            if (placements[index]++ > 0) ++out.counts.instances_expanded;
            const bool mesh_cast = filter.apply(mesh->mName.C_Str(), cast);
            const glm::vec3 color = material_color(scene, mesh);
            // Normals go through the inverse transpose of the placement (non-uniform scales).
            const glm::dmat3 normal_world = glm::transpose(glm::inverse(glm::dmat3(world)));
            const auto bytes_so_far = static_cast<std::uint64_t>(out.triangles.size()) * (sizeof(Triangle) + 1);
            if (bytes_so_far + static_cast<std::uint64_t>(mesh->mNumFaces) * (sizeof(Triangle) + 1) > max_memory_bytes)
                fail(path, memory_limit_message("the scene's triangles, every instance placed",
                                                bytes_so_far + static_cast<std::uint64_t>(mesh->mNumFaces) * (sizeof(Triangle) + 1),
                                                max_memory_bytes));
            faces_done += mesh->mNumFaces;  // of the meshes' own faces, not counting instances
            if (faces_total) report(0.7 + 0.3 * std::min(1.0, static_cast<double>(faces_done) / static_cast<double>(faces_total)));
            for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
                const aiFace& face = mesh->mFaces[f];
                if (face.mNumIndices < 3) {
                    ++out.counts.primitives_skipped;
                    continue;
                }
                if (face.mNumIndices > 3)
                    fail(path, fmt::format("mesh '{}' face {} has {} corners after triangulation", mesh->mName.C_Str(), f,
                                           face.mNumIndices));
                ++out.triangles_in;
                Triangle t;
                for (int c = 0; c < 3; ++c) {
                    const unsigned i = face.mIndices[c];
                    if (i >= mesh->mNumVertices)
                        fail(path, fmt::format("mesh '{}' face {} uses vertex {}, but it has {}", mesh->mName.C_Str(), f, i,
                                               mesh->mNumVertices));
                    const aiVector3D& p = mesh->mVertices[i];
                    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                        fail(path, fmt::format("mesh '{}' vertex {} is ({}, {}, {}): not finite", mesh->mName.C_Str(), i, p.x,
                                               p.y, p.z));
                    const glm::dvec4 w = world * glm::dvec4(p.x, p.y, p.z, 1.0);
                    t[c] = glm::vec3(w);
                    if (!std::isfinite(t[c].x) || !std::isfinite(t[c].y) || !std::isfinite(t[c].z))
                        fail(path, fmt::format("mesh '{}': the node transforms overflow float", mesh->mName.C_Str()));
                }
                out.triangles.push_back(t);
                out.caster.push_back(mesh_cast ? 1 : 0);
                out.base_color.push_back(color);
                for (int c = 0; c < 3; ++c) {
                    glm::vec3 n(0.0f);
                    if (mesh->HasNormals()) {
                        const aiVector3D& a = mesh->mNormals[face.mIndices[c]];
                        const glm::dvec3 w = normal_world * glm::dvec3(a.x, a.y, a.z);
                        const double len = glm::length(w);
                        if (std::isfinite(len) && len > 0.0) n = glm::vec3(w / len);  // else: computed
                    }
                    out.corner_normals.push_back(n);
                }
            }
        }
        for (unsigned c = v.node->mNumChildren; c-- > 0;)  // reversed: children come off in file order
            stack.push_back({v.node->mChildren[c], world, cast, v.depth + 1});
    }
    filter.check_all_used();
    // What assimp delivered is what the file places, or it dropped something quietly.
    if (scan && out.triangles_in != scan->triangles)
        fail(path, fmt::format("assimp delivered {} triangles, but the file places {}", out.triangles_in, scan->triangles));
    if (scan) out.counts.nodes = scan->nodes;  // assimp may add a root node of its own
    // Exactly degenerate triangles are dropped, their flags, colours and normals with them.
    std::size_t kept = 0;
    for (std::size_t i = 0; i < out.triangles.size(); ++i) {
        if (is_exactly_degenerate(out.triangles[i])) continue;
        out.triangles[kept] = out.triangles[i];
        out.caster[kept] = out.caster[i];
        out.base_color[kept] = out.base_color[i];
        for (std::size_t c = 0; c < 3; ++c) out.corner_normals[3 * kept + c] = out.corner_normals[3 * i + c];
        ++kept;
    }
    out.degenerate_removed = out.triangles.size() - kept;
    out.triangles.resize(kept);
    out.caster.resize(kept);
    out.base_color.resize(kept);
    out.corner_normals.resize(3 * kept);
    if (out.triangles.empty())
        fail(path, out.triangles_in == 0 ? fmt::format("no triangles ({} points and lines skipped)", out.counts.primitives_skipped)
                                         : "every triangle is degenerate");
    return out;
}

}  // namespace gridshadow
