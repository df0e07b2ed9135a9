// docs/design.md §4: round trip field by field; any flipped byte, any truncation, any inconsistent
// index makes the reader refuse the file.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include <fmt/format.h>

#include "atomic_file.hpp"
#include "byte_io.hpp"
#include "error.hpp"
#include "grid_builder.hpp"
#include "grid_file.hpp"
#include "grid_reference.hpp"

namespace gridshadow {
namespace {

GridScene small_grid_scene() {
    std::mt19937 rng(11);
    SceneGeometry scene = test::caster_scene(test::random_triangles(rng, 60, glm::vec3(0), glm::vec3(4), 1.0f));
    scene.caster[5] = 0;  // one receiver, so the caster flags are not all equal
    BuildOptions opt;
    opt.budget = 3;
    opt.coarse_resolution = glm::ivec3(2);
    opt.max_fine_resolution = 3;
    BuildReport report;
    GridScene gs{scene, build_grid(scene, opt, report)};
    return gs;
}

void expect_equal(const GridScene& a, const GridScene& b) {
    ASSERT_EQ(a.scene.triangles.size(), b.scene.triangles.size());
    for (std::size_t i = 0; i < a.scene.triangles.size(); ++i)
        for (int k = 0; k < 3; ++k) EXPECT_EQ(a.scene.triangles[i][k], b.scene.triangles[i][k]);
    EXPECT_EQ(a.scene.caster, b.scene.caster);
    EXPECT_EQ(a.grid.coarse.origin, b.grid.coarse.origin);
    EXPECT_EQ(a.grid.coarse.cell_size, b.grid.coarse.cell_size);
    EXPECT_EQ(a.grid.coarse.resolution, b.grid.coarse.resolution);
    EXPECT_EQ(a.grid.delta, b.grid.delta);
    EXPECT_EQ(a.grid.budget, b.grid.budget);
    ASSERT_EQ(a.grid.cells.size(), b.grid.cells.size());
    for (std::size_t i = 0; i < a.grid.cells.size(); ++i) {
        EXPECT_EQ(a.grid.cells[i].begin, b.grid.cells[i].begin);
        EXPECT_EQ(a.grid.cells[i].count, b.grid.cells[i].count);
    }
    ASSERT_EQ(a.grid.subgrids.size(), b.grid.subgrids.size());
    for (std::size_t i = 0; i < a.grid.subgrids.size(); ++i) {
        EXPECT_EQ(a.grid.subgrids[i].origin, b.grid.subgrids[i].origin);
        EXPECT_EQ(a.grid.subgrids[i].cell_size, b.grid.subgrids[i].cell_size);
        EXPECT_EQ(a.grid.subgrids[i].cells_begin, b.grid.subgrids[i].cells_begin);
        EXPECT_EQ(a.grid.subgrids[i].resolution_packed, b.grid.subgrids[i].resolution_packed);
    }
    EXPECT_EQ(a.grid.references, b.grid.references);
}

std::string refusal(std::span<const std::byte> bytes) {
    try {
        (void)parse_grid_scene(bytes, "test.gsg");
    } catch (const InputError& e) {
        return e.what();
    }
    return {};
}

TEST(GridFile, RoundTripFieldByField) {
    const GridScene gs = small_grid_scene();
    ASSERT_FALSE(gs.grid.subgrids.empty());
    const auto dir = std::filesystem::path(::testing::TempDir()) / "gsg_roundtrip";
    std::filesystem::create_directories(dir);
    const auto path = dir / "scene.gsg";
    const std::size_t n = write_grid_file(path, gs);
    EXPECT_EQ(n, std::filesystem::file_size(path));
    expect_equal(gs, read_grid_file(path));
    for (const auto& e : std::filesystem::directory_iterator(dir))
        EXPECT_EQ(e.path().filename(), "scene.gsg") << "temporary file left behind";
}

TEST(GridFile, FlippingAnyByteIsRefused) {
    const auto bytes = serialize_grid_scene(small_grid_scene());
    ASSERT_TRUE(refusal(bytes).empty());
    for (std::size_t i = 0; i < bytes.size(); ++i)
        for (uint8_t mask : {uint8_t{0x01}, uint8_t{0x80}}) {
            auto bad = bytes;
            bad[i] ^= std::byte{mask};
            const std::string why = refusal(bad);
            ASSERT_FALSE(why.empty()) << "byte " << i << " mask " << int(mask) << " accepted";
            ASSERT_EQ(why.rfind("test.gsg: ", 0), 0u) << why;
        }
}

TEST(GridFile, EveryTruncationIsRefused) {
    const auto bytes = serialize_grid_scene(small_grid_scene());
    for (std::size_t n = 0; n < bytes.size(); ++n)
        ASSERT_FALSE(refusal(std::span(bytes).first(n)).empty()) << "truncated to " << n;
    auto longer = bytes;
    longer.push_back(std::byte{0});
    EXPECT_NE(refusal(longer).find("trailing"), std::string::npos);
}

TEST(GridFile, NewerVersionIsRefusedByName) {
    auto bytes = serialize_grid_scene(small_grid_scene());
    const uint32_t v = kGridFileVersion + 1;
    std::memcpy(bytes.data() + 8, &v, 4);
    EXPECT_NE(refusal(bytes).find("newer"), std::string::npos) << refusal(bytes);
}

TEST(GridFile, InconsistentIndicesAreRefusedEvenWithValidChecksums) {
    const GridScene good = small_grid_scene();
    auto expect_refused = [&](GridScene gs, const char* keyword) {
        const std::string why = refusal(serialize_grid_scene(gs));
        EXPECT_NE(why.find(keyword), std::string::npos) << "got: '" << why << "'";
    };
    {
        GridScene gs = good;
        for (CellRecord& c : gs.grid.cells)
            if (!(c.count & kSubgridFlag) && c.count) {
                c.begin = static_cast<uint32_t>(gs.grid.references.size());
                break;
            }
        expect_refused(gs, "references");
    }
    {
        GridScene gs = good;
        gs.grid.references[0] = static_cast<uint32_t>(gs.scene.triangles.size());
        expect_refused(gs, "names triangle");
    }
    {
        GridScene gs = good;
        gs.grid.references[0] = 5;  // the receiver
        expect_refused(gs, "casts no shadow");
    }
    {
        GridScene gs = good;
        gs.grid.subgrids[0].cells_begin += 1;
        expect_refused(gs, "sub-grid");
    }
    {
        GridScene gs = good;
        gs.grid.subgrids[0].resolution_packed = pack_subgrid_resolution(glm::ivec3(0, 1, 1));
        expect_refused(gs, "resolution");
    }
    {
        GridScene gs = good;
        gs.scene.triangles[0][1].y = std::nanf("");
        expect_refused(gs, "NaN");
    }
    {
        GridScene gs = good;
        gs.grid.coarse.resolution.x = 3;
        expect_refused(gs, "");
        EXPECT_FALSE(refusal(serialize_grid_scene(gs)).empty());
    }
}

TEST(GridFile, UnwritableOutputLeavesNothing) {
    const auto dir = std::filesystem::path(::testing::TempDir()) / "gsg_missing_dir";
    std::filesystem::remove_all(dir);
    try {
        write_grid_file(dir / "x.gsg", small_grid_scene());
        FAIL() << "writing into a missing directory succeeded";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("x.gsg"), std::string::npos);
    }
    EXPECT_FALSE(std::filesystem::exists(dir));
}

TEST(GridFile, MissingFileIsAClearError) {
    try {
        (void)read_grid_file("/nonexistent/grid.gsg");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/grid.gsg: ", 0), 0u) << e.what();
    }
}

TEST(GridFile, CoordinatesBeyondTwoToTheSixtyAreRefused) {
    GridScene gs = small_grid_scene();
    gs.scene.triangles[0][1].y = 0x1p61f;  // finite, but its square overflows float
    EXPECT_NE(validate_grid_scene(gs).find("beyond +-2^60"), std::string::npos);
}

TEST(AtomicFile, StaleTemporariesOfDeadWritersAreRemovedLiveOnesKept) {
    const auto dir = std::filesystem::path(::testing::TempDir()) / "gsg_stale_temporaries";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const auto target = dir / "x.gsg";
    // A pid that cannot be running: above the kernel's pid_max ceiling (2^22).
    const auto dead = dir / "x.gsg.tmp.99999999";
    const auto live = dir / fmt::format("x.gsg.tmp.{}", static_cast<long>(::getppid()));
    const auto other = dir / "y.gsg.tmp.99999999";  // another output's: not ours to remove
    const auto not_a_pid = dir / "x.gsg.tmp.notes";
    for (const auto& p : {dead, live, other, not_a_pid}) std::ofstream(p) << "partial";
    write_grid_file(target, small_grid_scene());
    EXPECT_TRUE(std::filesystem::exists(target));
    EXPECT_FALSE(std::filesystem::exists(dead));
    EXPECT_TRUE(std::filesystem::exists(live));
    EXPECT_TRUE(std::filesystem::exists(other));
    EXPECT_TRUE(std::filesystem::exists(not_a_pid));
    std::filesystem::remove_all(dir);
}

TEST(AtomicFile, OutputPathIsCheckedBeforeAnyWork) {
    const auto dir = std::filesystem::path(::testing::TempDir()) / "gsg_output_checks";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir / "a_directory.gsg");
    const auto refusal_of = [](const std::filesystem::path& p) -> std::string {
        try {
            check_output_path(p);
        } catch (const InputError& e) {
            return e.what();
        }
        return {};
    };
    EXPECT_TRUE(refusal_of(dir / "fine.gsg").empty());
    EXPECT_NE(refusal_of(dir / "a_directory.gsg").find("is a directory"), std::string::npos);
    EXPECT_NE(refusal_of(dir / "missing" / "x.gsg").find("does not exist"), std::string::npos);
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace gridshadow
