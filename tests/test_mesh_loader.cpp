// Mesh loading through OpenMesh with the independent scan (docs/design.md §8): every failure mode
// is refused with "path: reason", good files arrive complete, in file order, with exact
// coordinates.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "error.hpp"
#include "mesh_loader.hpp"
#include "mesh_scan.hpp"

namespace glm {
// Readable failures for triangle comparisons (static: the test binary holds other test files).
static void PrintTo(const vec3& v, std::ostream* os) {
    *os << "(" << v.x << ", " << v.y << ", " << v.z << ")";
}
}  // namespace glm

namespace gridshadow {
namespace {

namespace fs = std::filesystem;
using Faces = std::vector<std::vector<int>>;  // 0-based vertex indices, polygons allowed
using Vertices = std::vector<glm::vec3>;

// ---- Writers ---------------------------------------------------------------------------------

template <class T>
void put(std::string& out, T value, bool big_endian = false) {
    auto bytes = std::bit_cast<std::array<char, sizeof(T)>>(value);
    if (big_endian) std::reverse(bytes.begin(), bytes.end());
    out.append(bytes.data(), bytes.size());
}

std::string obj_text(const Vertices& v, const Faces& f) {
    std::string s;
    for (const auto& p : v) s += fmt::format("v {} {} {}\n", p.x, p.y, p.z);
    for (const auto& face : f) {
        s += "f";
        for (int i : face) s += fmt::format(" {}", i + 1);
        s += "\n";
    }
    return s;
}

std::string off_text(const Vertices& v, const Faces& f) {
    std::string s = fmt::format("OFF\n{} {} 0\n", v.size(), f.size());
    for (const auto& p : v) s += fmt::format("{} {} {}\n", p.x, p.y, p.z);
    for (const auto& face : f) {
        s += fmt::format("{}", face.size());
        for (int i : face) s += fmt::format(" {}", i);
        s += "\n";
    }
    return s;
}

std::string off_binary(const Vertices& v, const Faces& f) {
    std::string s = "OFF BINARY\n";
    put<std::uint32_t>(s, static_cast<std::uint32_t>(v.size()));
    put<std::uint32_t>(s, static_cast<std::uint32_t>(f.size()));
    put<std::uint32_t>(s, 0);
    for (const auto& p : v)
        for (int c = 0; c < 3; ++c) put<float>(s, p[c]);
    for (const auto& face : f) {
        put<std::uint32_t>(s, static_cast<std::uint32_t>(face.size()));
        for (int i : face) put<std::uint32_t>(s, static_cast<std::uint32_t>(i));
    }
    return s;
}

std::string ply_header(std::string_view format, std::size_t nv, std::size_t nf) {
    return fmt::format(
        "ply\nformat {} 1.0\ncomment made by test_mesh_loader\nelement vertex {}\nproperty float "
        "x\n"
        "property float y\nproperty float z\nelement face {}\nproperty list uchar int "
        "vertex_indices\nend_header\n",
        format, nv, nf);
}

std::string ply_ascii(const Vertices& v, const Faces& f) {
    std::string s = ply_header("ascii", v.size(), f.size());
    for (const auto& p : v) s += fmt::format("{} {} {}\n", p.x, p.y, p.z);
    for (const auto& face : f) {
        s += fmt::format("{}", face.size());
        for (int i : face) s += fmt::format(" {}", i);
        s += "\n";
    }
    return s;
}

std::string ply_binary(const Vertices& v, const Faces& f, bool big_endian) {
    std::string s =
        ply_header(big_endian ? "binary_big_endian" : "binary_little_endian", v.size(), f.size());
    for (const auto& p : v)
        for (int c = 0; c < 3; ++c) put<float>(s, p[c], big_endian);
    for (const auto& face : f) {
        put<std::uint8_t>(s, static_cast<std::uint8_t>(face.size()));
        for (int i : face) put<std::int32_t>(s, i, big_endian);
    }
    return s;
}

std::string stl_ascii(const std::vector<Triangle>& tris) {
    std::string s = "solid test\n";
    for (const auto& t : tris) {
        s += "  facet normal 0 0 1\n    outer loop\n";
        for (const auto& p : t) s += fmt::format("      vertex {} {} {}\n", p.x, p.y, p.z);
        s += "    endloop\n  endfacet\n";
    }
    return s + "endsolid test\n";
}

std::string stl_binary(const std::vector<Triangle>& tris) {
    std::string s(80, ' ');
    put<std::uint32_t>(s, static_cast<std::uint32_t>(tris.size()));
    for (const auto& t : tris) {
        for (float n : {0.0f, 0.0f, 1.0f}) put<float>(s, n);
        for (const auto& p : t)
            for (int c = 0; c < 3; ++c) put<float>(s, p[c]);
        put<std::uint16_t>(s, 0);
    }
    return s;
}

// ---- The reference mesh: a tetrahedron, coordinates that only round-trip exactly -------------

const Vertices kVertices = {
    {0.1f, -1.25f, 3.0f}, {2.0f, 0.0f, -0.75f}, {-1.5f, 4.0f, 0.25f}, {0.0f, 0.125f, 8.5f}};
const Faces kFaces = {{0, 1, 2}, {0, 3, 1}, {1, 3, 2}, {2, 3, 0}};

std::vector<Triangle> triangles_of(const Vertices& v, const Faces& f) {
    std::vector<Triangle> out;
    for (const auto& face : f)
        for (std::size_t i = 1; i + 1 < face.size(); ++i)
            out.push_back({v[face[0]], v[face[i]], v[face[i + 1]]});
    return out;
}

const std::vector<Triangle> kTriangles = triangles_of(kVertices, kFaces);

// ---- Fixture ---------------------------------------------------------------------------------

class MeshLoader : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::path(::testing::TempDir()) / fmt::format("gridshadow_mesh_loader_{}_{}",
                                                            static_cast<long>(::getpid()),
                                                            info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    fs::path write(const std::string& name, std::string_view bytes) const {
        const fs::path path = dir_ / name;
        std::ofstream(path, std::ios::binary)
            .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        return path;
    }

    fs::path dir_;
};

// Loading `path` throws InputError "path: ..." with `keyword` in it, on one line.
::testing::AssertionResult refused(const fs::path& path, std::string_view keyword) {
    std::string message;
    try {
        const LoadedMesh mesh = load_mesh(path);
        return ::testing::AssertionFailure()
               << path << " loaded " << mesh.triangles.size() << " triangles";
    } catch (const InputError& e) {
        message = e.what();
    }
    if (!message.starts_with(path.string() + ": "))
        return ::testing::AssertionFailure() << "message does not start with the path: " << message;
    if (message.find(keyword) == std::string::npos)
        return ::testing::AssertionFailure() << "message lacks '" << keyword << "': " << message;
    if (message.find('\n') != std::string::npos)
        return ::testing::AssertionFailure() << "message has several lines: " << message;
    return ::testing::AssertionSuccess() << message;
}

void expect_reference(const fs::path& path) {
    const LoadedMesh mesh = load_mesh(path);
    EXPECT_EQ(mesh.triangles, kTriangles) << path;
    EXPECT_EQ(mesh.triangles_in, 4u);
    EXPECT_EQ(mesh.degenerate_removed, 0u);
}

// ---- Good files in every format --------------------------------------------------------------

TEST_F(MeshLoader, GoodObj) { expect_reference(write("mesh.obj", obj_text(kVertices, kFaces))); }

TEST_F(MeshLoader, GoodObjWithSlashesNegativeIndicesAndComments) {
    const std::string text =
        "# tetrahedron\nmtllib none.mtl\no tet\n"
        "v 0.1 -1.25 3\nv 2 0 -0.75\nv -1.5 4 0.25\n"
        "vt 0 0\nvt 1 0\nvn 0 0 1\n"
        "f 1/1/1 2/2/1 3//1   # a comment\n"
        "v 0 0.125 8.5\n"
        "f -4 -1 -3\n"  // 1 4 2, relative to the vertices so far
        "f 2/1 4/2 3/1\n"
        "g rest\ns off\nf 3 -1 1\n";
    expect_reference(write("mesh.obj", text));
}

TEST_F(MeshLoader, GoodOffAscii) {
    expect_reference(write("mesh.off", off_text(kVertices, kFaces)));
}

TEST_F(MeshLoader, GoodOffBinary) {
    expect_reference(write("mesh.off", off_binary(kVertices, kFaces)));
}

TEST_F(MeshLoader, GoodPlyAscii) {
    expect_reference(write("mesh.ply", ply_ascii(kVertices, kFaces)));
}

TEST_F(MeshLoader, GoodPlyBinaryLittleEndian) {
    expect_reference(write("mesh.ply", ply_binary(kVertices, kFaces, false)));
}

TEST_F(MeshLoader, GoodPlyBinaryBigEndian) {
    expect_reference(write("mesh.ply", ply_binary(kVertices, kFaces, true)));
}

TEST_F(MeshLoader, GoodPlyBinaryWithExtraPropertiesAndElements) {
    std::string s =
        "ply\nformat binary_little_endian 1.0\nelement material 1\nproperty float shine\n"
        "element vertex 4\nproperty double x\nproperty double y\nproperty double z\nproperty float "
        "nx\n"
        "property float ny\nproperty float nz\nproperty uchar red\nproperty uchar green\nproperty "
        "uchar blue\n"
        "property int quality\nelement face 4\nproperty list uint8 uint vertex_indices\nproperty "
        "uchar flags\n"
        "property float weight\nelement edge 1\nproperty int vertex1\nproperty int "
        "vertex2\nend_header\n";
    put<float>(s, 0.5f);
    for (const auto& p : kVertices) {
        for (int c = 0; c < 3; ++c) put<double>(s, p[c]);
        for (float n : {0.0f, 0.0f, 1.0f}) put<float>(s, n);
        for (std::uint8_t c : {10, 20, 30}) put<std::uint8_t>(s, c);
        put<std::int32_t>(s, -7);
    }
    for (const auto& f : kFaces) {
        put<std::uint8_t>(s, 3);
        for (int i : f) put<std::uint32_t>(s, static_cast<std::uint32_t>(i));
        put<std::uint8_t>(s, 1);
        put<float>(s, 2.5f);
    }
    put<std::int32_t>(s, 0);
    put<std::int32_t>(s, 1);
    expect_reference(write("mesh.ply", s));
}

TEST_F(MeshLoader, GoodStlAscii) { expect_reference(write("mesh.stl", stl_ascii(kTriangles))); }

TEST_F(MeshLoader, GoodStlBinary) { expect_reference(write("mesh.stl", stl_binary(kTriangles))); }

TEST_F(MeshLoader, GoodStlBinaryWhoseHeaderStartsWithSolid) {
    std::string s = stl_binary(kTriangles);
    s.replace(0, 11, "solid maker");
    expect_reference(write("mesh.stl", s));
}

TEST_F(MeshLoader, ExtensionIsCaseInsensitive) {
    expect_reference(write("MESH.OBJ", obj_text(kVertices, kFaces)));
    expect_reference(write("mesh.Stl", stl_binary(kTriangles)));
}

// ---- Files that cannot be read ---------------------------------------------------------------

TEST_F(MeshLoader, MissingFile) { EXPECT_TRUE(refused(dir_ / "missing.obj", "no such file")); }

TEST_F(MeshLoader, UnknownExtension) {
    EXPECT_TRUE(refused(write("mesh.xyz", obj_text(kVertices, kFaces)),
                        "supported: .obj, .off, .ply, .stl"));
    EXPECT_TRUE(refused(write("mesh", obj_text(kVertices, kFaces)), "unknown mesh format"));
}

TEST_F(MeshLoader, EmptyFileInEachFormat) {
    for (const char* name : {"empty.obj", "empty.off", "empty.ply", "empty.stl"})
        EXPECT_TRUE(refused(write(name, ""), "empty file"));
}

TEST_F(MeshLoader, GarbageInEachFormat) {
    const std::string garbage = "this is not a mesh\n\x01\x02 1 2 3 garbage\nmore garbage\n";
    EXPECT_TRUE(refused(write("garbage.obj", garbage), "no triangles"));
    EXPECT_TRUE(refused(write("garbage.off", garbage), "not an OFF file"));
    EXPECT_TRUE(refused(write("garbage.ply", garbage), "not a PLY file"));
    EXPECT_TRUE(refused(write("garbage.stl", garbage), "not an STL file"));
}

TEST_F(MeshLoader, BinaryGarbageStl) {
    std::string garbage(300, '\0');
    for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = static_cast<char>(i * 37 % 251);
    EXPECT_TRUE(refused(write("garbage.stl", garbage), "binary STL"));
}

// ---- Truncation and declared counts ----------------------------------------------------------

TEST_F(MeshLoader, TruncatedAsciiOff) {
    std::string s = off_text(kVertices, kFaces);
    s.resize(s.size() - 3);  // "3 2 3 0\n" -> "3 2 3"
    // OpenMesh itself would make up the missing index and load 4 plausible triangles.
    EXPECT_TRUE(refused(write("mesh.off", s), "truncated"));
    EXPECT_TRUE(refused(write("mesh.off", s), "line 10"));
}

TEST_F(MeshLoader, TruncatedAsciiOffInsideTheVertices) {
    std::string s = off_text(kVertices, kFaces);
    s.resize(s.find("0 0.125"));
    EXPECT_TRUE(refused(write("mesh.off", s), "truncated"));
}

TEST_F(MeshLoader, OffWithHugeDeclaredCounts) {
    // OpenMesh would throw std::bad_alloc reserving for these.
    EXPECT_TRUE(refused(write("mesh.off", "OFF\n4000000000 4000000000 0\n0 0 0\n"), "cannot fit"));
    EXPECT_TRUE(refused(write("mesh.off", "OFF\n3 99999999999 0\n0 0 0\n1 0 0\n0 1 0\n"),
                        "bad face count"));
}

TEST_F(MeshLoader, OffWithMoreFacesThanDeclared) {
    std::string s = off_text(kVertices, kFaces);
    s.replace(s.find("4 4 0"), 5, "4 3 0");
    EXPECT_TRUE(refused(write("mesh.off", s), "unexpected data after the last face"));
}

TEST_F(MeshLoader, TruncatedBinaryStl) {
    std::string s = stl_binary(kTriangles);
    s.resize(s.size() - 20);
    // OpenMesh would take it for ASCII STL and load nothing, successfully.
    EXPECT_TRUE(refused(write("mesh.stl", s), "truncated"));
}

TEST_F(MeshLoader, TruncatedAsciiStl) {
    std::string s = stl_ascii(kTriangles);
    s.resize(s.find("endsolid"));
    EXPECT_TRUE(refused(write("mesh.stl", s), "truncated"));
    s.resize(s.rfind("vertex"));
    EXPECT_TRUE(refused(write("mesh.stl", s), "truncated"));
}

TEST_F(MeshLoader, TruncatedBinaryPly) {
    std::string s = ply_binary(kVertices, kFaces, false);
    s.resize(s.size() - 5);
    EXPECT_TRUE(refused(write("mesh.ply", s), "truncated"));
    s = ply_binary(kVertices, kFaces, true);
    s.resize(s.size() - 30);  // inside the vertices
    EXPECT_TRUE(refused(write("mesh.ply", s), "truncated"));
}

TEST_F(MeshLoader, TruncatedAsciiPly) {
    std::string s = ply_ascii(kVertices, kFaces);
    s.resize(s.size() - 3);
    EXPECT_TRUE(refused(write("mesh.ply", s), "truncated"));
}

TEST_F(MeshLoader, PlyWithHugeDeclaredCounts) {
    std::string s = ply_binary(kVertices, kFaces, false);
    s.replace(s.find("vertex 4"), 8, "vertex 4000000000");
    EXPECT_TRUE(refused(write("mesh.ply", s), "cannot fit"));
}

// ---- Indices ---------------------------------------------------------------------------------

TEST_F(MeshLoader, ObjIndexOutOfRange) {
    // OpenMesh would drop the face and load the other three.
    const std::string s = obj_text(kVertices, {{0, 1, 2}, {0, 3, 1}, {1, 3, 9}, {2, 3, 0}});
    EXPECT_TRUE(
        refused(write("mesh.obj", s), "mesh.obj: line 7: face index 10 out of range (1..4)"));
}

TEST_F(MeshLoader, ObjIndexZero) {
    const std::string s = obj_text(kVertices, {}) + "f 0 1 2\n";
    EXPECT_TRUE(refused(write("mesh.obj", s), "line 5: face index 0"));
}

TEST_F(MeshLoader, ObjRelativeIndexOutOfRange) {
    const std::string s = obj_text(kVertices, {}) + "f -1 -2 -5\n";
    EXPECT_TRUE(refused(write("mesh.obj", s), "relative face index -5 out of range"));
}

TEST_F(MeshLoader, ObjNonNumericIndex) {
    const std::string s = obj_text(kVertices, {}) + "f 1 2 x3\n";
    EXPECT_TRUE(refused(write("mesh.obj", s), "bad face index 'x3'"));
}

TEST_F(MeshLoader, OffAndPlyIndexOutOfRange) {
    const Faces bad = {{0, 1, 2}, {0, 3, 4}};
    EXPECT_TRUE(
        refused(write("mesh.off", off_text(kVertices, bad)), "face index 4 out of range (0..3)"));
    EXPECT_TRUE(
        refused(write("mesh.ply", ply_ascii(kVertices, bad)), "face index 4 out of range (0..3)"));
    EXPECT_TRUE(refused(write("mesh.ply", ply_binary(kVertices, bad, true)),
                        "index 4 out of range (0..3)"));
    EXPECT_TRUE(
        refused(write("mesh.off", off_binary(kVertices, bad)), "index 4 out of range (0..3)"));
}

TEST_F(MeshLoader, FaceWithFewerThanThreeVertices) {
    EXPECT_TRUE(refused(write("mesh.obj", obj_text(kVertices, {{0, 1, 2}, {0, 1}})), "at least 3"));
    EXPECT_TRUE(refused(write("mesh.off", off_text(kVertices, {{0, 1, 2}, {0, 1}})), "at least 3"));
    EXPECT_TRUE(refused(write("mesh.ply", ply_binary(kVertices, {{0, 1, 2}, {0, 1}}, false)),
                        "at least 3"));
}

TEST_F(MeshLoader, PolygonWithRepeatedIndexRefused) {
    // OpenMesh's OBJ reader would shrink it to a triangle, its importer would drop it for OFF/PLY.
    const Faces f = {{0, 1, 2}, {0, 1, 1, 3}};
    EXPECT_TRUE(refused(write("mesh.obj", obj_text(kVertices, f)), "repeated vertex index"));
    EXPECT_TRUE(refused(write("mesh.off", off_text(kVertices, f)), "repeated vertex index"));
    EXPECT_TRUE(refused(write("mesh.ply", ply_ascii(kVertices, f)), "repeated vertex index"));
}

// ---- Non-finite and non-numeric coordinates --------------------------------------------------

TEST_F(MeshLoader, NanCoordinate) {
    // OpenMesh would skip the OBJ vertex and shift every later index onto the wrong vertex.
    std::string obj = obj_text(kVertices, kFaces);
    obj.replace(obj.find("-1.25"), 5, "nan");
    EXPECT_TRUE(refused(write("mesh.obj", obj), "line 1: non-finite coordinate 'nan'"));

    std::vector<Triangle> tris = kTriangles;
    tris[2][1].y = std::numeric_limits<float>::quiet_NaN();
    EXPECT_TRUE(refused(write("mesh.stl", stl_binary(tris)),
                        "triangle 2: non-finite vertex coordinate nan"));

    Vertices v = kVertices;
    v[3].z = std::numeric_limits<float>::quiet_NaN();
    EXPECT_TRUE(refused(write("mesh.ply", ply_binary(v, kFaces, false)),
                        "vertex 3: non-finite coordinate z = nan"));
    EXPECT_TRUE(
        refused(write("mesh.off", off_binary(v, kFaces)), "vertex 3: non-finite coordinate nan"));
}

TEST_F(MeshLoader, InfCoordinate) {
    std::string off = off_text(kVertices, kFaces);
    off.replace(off.find("-0.75"), 5, "-inf");
    EXPECT_TRUE(refused(write("mesh.off", off), "line 4: non-finite coordinate '-inf'"));

    std::string stl = stl_ascii(kTriangles);
    stl.replace(stl.find("8.5"), 3, "1e39");  // overflows float
    EXPECT_TRUE(refused(write("mesh.stl", stl), "non-finite coordinate '1e39'"));

    Vertices v = kVertices;
    v[1].x = std::numeric_limits<float>::infinity();
    EXPECT_TRUE(refused(write("mesh.ply", ply_binary(v, kFaces, true)),
                        "vertex 1: non-finite coordinate x = inf"));
    EXPECT_TRUE(refused(write("mesh.ply", ply_ascii(v, kFaces)), "non-finite coordinate 'inf'"));
}

TEST_F(MeshLoader, NonNumericCoordinate) {
    std::string s = obj_text(kVertices, kFaces);
    s.replace(s.find("-1.25"), 5, "-1,25");
    EXPECT_TRUE(refused(write("mesh.obj", s), "expected a number, found '-1,25'"));
    EXPECT_TRUE(refused(write("short.obj", "v 1 2\nv 0 0 0\nv 1 0 0\nf 1 2 3\n"),
                        "line 1: vertex needs 3 coordinates"));
}

// ---- Polygons, non-manifold faces, degenerate triangles --------------------------------------

const Vertices kSquare = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5f, 1.5f, 0}};

TEST_F(MeshLoader, PolygonsAreFanTriangulated) {
    const std::vector<Triangle> quad = {{kSquare[0], kSquare[1], kSquare[2]},
                                        {kSquare[0], kSquare[2], kSquare[3]}};
    for (const std::string name : {"quad.obj", "quad.ply"}) {
        const std::string text = name.ends_with(".obj")
                                     ? obj_text(kSquare, {{0, 1, 2, 3}})
                                     : ply_binary(kSquare, {{0, 1, 2, 3}}, false);
        const LoadedMesh mesh = load_mesh(write(name, text));
        EXPECT_EQ(mesh.triangles, quad) << name;
        EXPECT_EQ(mesh.triangles_in, 2u);
        EXPECT_EQ(mesh.degenerate_removed, 0u);
    }
    const LoadedMesh pentagon =
        load_mesh(write("pentagon.off", off_text(kSquare, {{0, 1, 2, 4, 3}})));
    EXPECT_EQ(pentagon.triangles, triangles_of(kSquare, {{0, 1, 2, 4, 3}}));
    EXPECT_EQ(pentagon.triangles_in, 3u);
}

TEST_F(MeshLoader, NonManifoldFacesAreKept) {
    // Three triangles on one edge, the last two in the same orientation as the first.
    const Vertices v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, -1, 0}};
    const Faces f = {{0, 1, 2}, {0, 1, 3}, {0, 1, 4}};
    const LoadedMesh mesh = load_mesh(write("fin.obj", obj_text(v, f)));
    EXPECT_EQ(mesh.triangles, triangles_of(v, f));
    EXPECT_EQ(mesh.triangles_in, 3u);
    EXPECT_EQ(mesh.degenerate_removed, 0u);
}

TEST_F(MeshLoader, NonManifoldQuadsAreKeptWhole) {
    // Regression: with a TriMesh, OpenMesh silently loses a fan triangle of a non-manifold quad.
    const Vertices v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, -1, 0}, {0, -1, 1}};
    const Faces f = {{0, 1, 2}, {0, 1, 3}, {0, 1, 4, 5}, {1, 0, 5, 4}};
    for (const std::string name : {"quads.obj", "quads.off", "quads.ply"}) {
        const std::string text = name.ends_with(".obj")   ? obj_text(v, f)
                                 : name.ends_with(".off") ? off_text(v, f)
                                                          : ply_ascii(v, f);
        const LoadedMesh mesh = load_mesh(write(name, text));
        EXPECT_EQ(mesh.triangles, triangles_of(v, f)) << name;
        EXPECT_EQ(mesh.triangles_in, 6u);
    }
}

TEST_F(MeshLoader, DegenerateTrianglesAreDroppedAndCounted) {
    // A good triangle, a collinear one with distinct vertices, one with a repeated index.
    const Vertices v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {3, 3, 3}};
    const Faces f = {{0, 3, 1}, {0, 1, 2}, {4, 2, 4}, {2, 1, 4}};
    const std::vector<Triangle> kept = {{v[0], v[1], v[2]}, {v[2], v[1], v[4]}};
    for (const std::string name : {"degenerate.obj", "degenerate.off", "degenerate.ply"}) {
        const std::string text = name.ends_with(".obj")   ? obj_text(v, f)
                                 : name.ends_with(".off") ? off_text(v, f)
                                                          : ply_binary(v, f, false);
        const LoadedMesh mesh = load_mesh(write(name, text));
        EXPECT_EQ(mesh.triangles, kept) << name;
        EXPECT_EQ(mesh.triangles_in, 4u) << name;
        EXPECT_EQ(mesh.degenerate_removed, 2u) << name;
    }
}

TEST_F(MeshLoader, StlFacetsWithEqualVerticesAreDroppedAndCounted) {
    // OpenMesh merges equal STL vertices (also +0 and -0), turning such facets into repeated-index
    // ones.
    const glm::vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0}, d{3, 0, 0};
    const std::vector<Triangle> tris = {
        {a, b, c}, {b, b, c}, {a, glm::vec3{-0.0f, 0, 0}, c}, {a, b, d}, {b, d, c}};
    for (const std::string name : {"ascii.stl", "binary.stl"}) {
        const LoadedMesh mesh =
            load_mesh(write(name, name == "ascii.stl" ? stl_ascii(tris) : stl_binary(tris)));
        EXPECT_EQ(mesh.triangles, (std::vector<Triangle>{tris[0], tris[4]})) << name;
        EXPECT_EQ(mesh.triangles_in, 5u) << name;
        EXPECT_EQ(mesh.degenerate_removed, 3u) << name;
    }
}

TEST_F(MeshLoader, AllDegenerateRefused) {
    const Vertices v = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
    EXPECT_TRUE(refused(write("line.obj", obj_text(v, {{0, 1, 2}, {1, 2, 3}})),
                        "all 2 triangles are degenerate"));
    EXPECT_TRUE(refused(write("repeat.off", off_text(kVertices, {{0, 0, 1}})),
                        "all 1 triangles are degenerate"));
}

TEST_F(MeshLoader, NoTrianglesRefused) {
    EXPECT_TRUE(refused(write("points.obj", obj_text(kVertices, {})), "no triangles"));
    EXPECT_TRUE(refused(write("points.ply", ply_ascii(kVertices, {})), "no triangles"));
    EXPECT_TRUE(refused(write("none.stl", stl_binary({})), "no triangles"));
}

// ---- Layouts OpenMesh misreads without an error ----------------------------------------------

TEST_F(MeshLoader, OffCountsOnTheHeaderLineRefused) {
    std::string s = off_text(kVertices, kFaces);
    s.replace(0, 4, "OFF ");  // OpenMesh would read no faces
    EXPECT_TRUE(refused(write("mesh.off", s), "not an OFF file"));
}

TEST_F(MeshLoader, OffCommentRefused) {
    std::string s = off_text(kVertices, kFaces);
    s.insert(4, "# made by hand\n");  // OpenMesh would read no faces
    EXPECT_TRUE(refused(write("mesh.off", s), "line 2: comments are not supported"));
}

TEST_F(MeshLoader, OffFaceColoursWithoutColourHeaderRefused) {
    std::string s = off_text(kVertices, kFaces);
    s.replace(s.find("3 0 1 2\n"), 8, "3 0 1 2 255 0 0\n");
    EXPECT_TRUE(refused(write("mesh.off", s), "COFF"));
}

TEST_F(MeshLoader, PlyCommentJustBeforeBinaryDataRefused) {
    std::string s = ply_binary(kVertices, kFaces, false);
    s.insert(s.find("end_header"), "comment last words\n");  // OpenMesh would start one byte late
    EXPECT_TRUE(refused(write("mesh.ply", s), "misplaces the binary data"));
}

TEST_F(MeshLoader, PlyUnsupportedListsRefused) {
    // OpenMesh refuses the file for an int32 count and misreads any list but the vertex indices.
    std::string s = ply_ascii(kVertices, kFaces);
    s.replace(s.find("list uchar int"), 14, "list int32 int");
    EXPECT_TRUE(refused(write("count.ply", s), "list count type 'int32' is not supported"));
    s = ply_ascii(kVertices, kFaces);
    s.insert(s.find("end_header"), "property list uchar float texcoord\n");
    EXPECT_TRUE(refused(write("texcoord.ply", s),
                        "list property 'texcoord' of element 'face' is not supported"));
}

TEST_F(MeshLoader, PlyFacePropertyBeforeIndicesRefused) {
    // Regression: OpenMesh 9 discards such a property from the layout and loads no faces.
    for (const bool binary : {false, true}) {
        std::string s =
            binary ? ply_binary(kVertices, kFaces, false) : ply_ascii(kVertices, kFaces);
        s.insert(s.find("property list"), "property uchar flags\n");
        EXPECT_TRUE(refused(write("mesh.ply", s), "face property 'flags' before vertex_indices"));
    }
}

TEST_F(MeshLoader, StlNameContainingOuterRefused) {
    std::string s = stl_ascii(kTriangles);
    s.replace(0, 10, "solid outer_shell");  // OpenMesh would take this line for a facet
    EXPECT_TRUE(
        refused(write("mesh.stl", s), "line 1: OpenMesh takes any line containing 'outer'"));
}

TEST_F(MeshLoader, CountMismatchAfterOpenMeshRefused) {
    // Two vertices 1.5 FLT_MIN apart, both within FLT_MIN of an earlier vertex: OpenMesh merges
    // both into it and drops the facet, which the scan (comparing within the facet) expects.
    // The face-count check after OpenMesh is the backstop for such differences.
    const float m = 0.75f * std::numeric_limits<float>::min();
    const std::vector<Triangle> tris = {
        {glm::vec3{0, 0, 0}, glm::vec3{1, 0, 0}, glm::vec3{0, 1, 0}},
        {glm::vec3{-m, 0, 0}, glm::vec3{m, 0, 0}, glm::vec3{0, 0, 1}}};
    EXPECT_TRUE(refused(write("mesh.stl", stl_binary(tris)),
                        "OpenMesh loaded 1 triangles but the file holds 2"));
}

// ---- Fuzz findings and limits (tests/fuzz, docs/errors.md) ------------------------------------

TEST_F(MeshLoader, BinaryOffEndingAfterItsHeaderRefused) {
    // Regression (fuzz_off, ASan): without a newline after "OFF BINARY" the scan started one byte
    // past the end, its remaining-size check underflowed and it read out of bounds.
    EXPECT_TRUE(refused(write("mesh.off", "OFF BINARY"), "file ends before the counts"));
    EXPECT_TRUE(refused(write("mesh.off", "OFF BINARY\n"), "file ends before the counts"));
}

TEST_F(MeshLoader, PlyVersionOtherThanOneRefused) {
    // Regression (fuzz_ply, timeout): OpenMesh loops forever on a version it cannot read as a
    // number ("format ascii abc"); only 1.0 is accepted now.
    for (const char* version : {"abc", "%.0", "1.0x", "2.0"}) {
        std::string s = ply_ascii(kVertices, kFaces);
        s.replace(s.find("1.0"), 3, version);
        EXPECT_TRUE(refused(write("mesh.ply", s), "PLY version")) << version;
    }
    std::string one = ply_ascii(kVertices, kFaces);
    one.replace(one.find("1.0"), 3, "1");
    expect_reference(write("mesh.ply", one));
}

TEST_F(MeshLoader, MemoryLimitRefusesBeforeReading) {
    const fs::path path = write("mesh.obj", obj_text(kVertices, kFaces));
    const auto message = [&](std::uint64_t limit) -> std::string {
        try {
            (void)load_mesh(path, limit);
        } catch (const InputError& e) {
            return e.what();
        }
        return {};
    };
    // Smaller than the file: refused before the scan reads it.
    const std::string file = message(8);
    EXPECT_NE(file.find("reading the file needs"), std::string::npos) << file;
    EXPECT_NE(file.find("--max-memory"), std::string::npos) << file;
    // The file fits, its 4 triangles at kLoadBytesPerTriangle each do not.
    const std::string tris = message(fs::file_size(path) + kLoadBytesPerTriangle);
    EXPECT_NE(tris.find("loading the mesh needs"), std::string::npos) << tris;
    EXPECT_NE(tris.find("(4 triangles)"), std::string::npos) << tris;
    EXPECT_TRUE(message(4 * kLoadBytesPerTriangle + fs::file_size(path)).empty());
}

TEST_F(MeshLoader, ScanOfBytesInMemoryMatchesTheScanOfTheFile) {
    const std::string text = obj_text(kVertices, kFaces);
    const MeshScan from_file = scan_mesh(write("mesh.obj", text), MeshFormat::obj);
    const MeshScan in_memory = scan_mesh_data(text, "mesh.obj", MeshFormat::obj);
    EXPECT_EQ(from_file.faces, in_memory.faces);
    EXPECT_EQ(from_file.triangles, in_memory.triangles);
    try {
        (void)scan_mesh_data("", "named.stl", MeshFormat::stl);
        ADD_FAILURE() << "empty bytes accepted";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "named.stl: empty file");
    }
}

}  // namespace
}  // namespace gridshadow
