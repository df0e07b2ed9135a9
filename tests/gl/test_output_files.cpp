#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "image_io.hpp"
#include "npy.hpp"

namespace gridshadow {
namespace {

namespace fs = std::filesystem;

/// A fresh directory under the system temp dir, removed with the object.
class TempDir {
public:
    TempDir() {
        path_ = fs::temp_directory_path() /
                ("gridshadow_gl_test_" + std::to_string(::getpid()) + "_" +
                 ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    ~TempDir() {
        std::error_code ignored;
        fs::remove_all(path_, ignored);
    }
    [[nodiscard]] const fs::path& path() const { return path_; }

private:
    fs::path path_;
};

std::vector<unsigned char> read_all(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The parts of a .npy file, parsed independently of the writer.
struct ParsedNpy {
    std::string header;  // the dict text, including the padding and '\n'
    std::size_t data_offset = 0;
    std::vector<unsigned char> data;
};

ParsedNpy parse_npy(const std::vector<unsigned char>& bytes) {
    ParsedNpy parsed;
    EXPECT_GE(bytes.size(), 10u);
    if (bytes.size() < 10) return parsed;
    EXPECT_EQ(std::memcmp(bytes.data(), "\x93NUMPY", 6), 0);
    EXPECT_EQ(bytes[6], 1);  // format 1.0
    EXPECT_EQ(bytes[7], 0);
    const std::size_t header_length = bytes[8] | (static_cast<std::size_t>(bytes[9]) << 8);
    parsed.data_offset = 10 + header_length;
    EXPECT_LE(parsed.data_offset, bytes.size());
    parsed.header.assign(bytes.begin() + 10,
                         bytes.begin() + static_cast<std::ptrdiff_t>(parsed.data_offset));
    parsed.data.assign(bytes.begin() + static_cast<std::ptrdiff_t>(parsed.data_offset),
                       bytes.end());
    return parsed;
}

/// Entries of `dir`, to prove a failed write left nothing behind.
std::size_t entry_count(const fs::path& dir) {
    return static_cast<std::size_t>(
        std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(Npy, FloatArrayRoundTrips) {
    const TempDir dir;
    const std::vector<float> values = {0.0f, -1.5f, 3.25f, 1e30f, -0.0f, 7.0f};
    const fs::path path = dir.path() / "values.npy";
    write_npy(path, values, {2, 3});
    const ParsedNpy parsed = parse_npy(read_all(path));
    EXPECT_EQ(parsed.data_offset % 64, 0u);
    EXPECT_EQ(parsed.header.back(), '\n');
    EXPECT_NE(parsed.header.find("'descr': '<f4'"), std::string::npos) << parsed.header;
    EXPECT_NE(parsed.header.find("'fortran_order': False"), std::string::npos) << parsed.header;
    EXPECT_NE(parsed.header.find("'shape': (2, 3)"), std::string::npos) << parsed.header;
    ASSERT_EQ(parsed.data.size(), values.size() * sizeof(float));
    EXPECT_EQ(std::memcmp(parsed.data.data(), values.data(), parsed.data.size()), 0);
    EXPECT_EQ(entry_count(dir.path()), 1u);  // no temporary left next to it
}

TEST(Npy, IntAndByteArraysUseTheirDtypesAndShapes) {
    const TempDir dir;
    const std::vector<std::int32_t> ints = {-1, 0, 1, 2147483647};
    write_npy(dir.path() / "ints.npy", ints, {4});
    const ParsedNpy parsed_ints = parse_npy(read_all(dir.path() / "ints.npy"));
    EXPECT_EQ(parsed_ints.data_offset % 64, 0u);
    EXPECT_NE(parsed_ints.header.find("'descr': '<i4'"), std::string::npos);
    EXPECT_NE(parsed_ints.header.find("'shape': (4,)"), std::string::npos) << parsed_ints.header;
    ASSERT_EQ(parsed_ints.data.size(), 16u);
    EXPECT_EQ(std::memcmp(parsed_ints.data.data(), ints.data(), 16), 0);

    std::vector<std::uint8_t> bytes(2 * 3 * 4 * 5);
    for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(i * 7);
    write_npy(dir.path() / "bytes.npy", bytes, {2, 3, 4, 5});
    const ParsedNpy parsed_bytes = parse_npy(read_all(dir.path() / "bytes.npy"));
    EXPECT_EQ(parsed_bytes.data_offset % 64, 0u);
    EXPECT_NE(parsed_bytes.header.find("'descr': '|u1'"), std::string::npos);
    EXPECT_NE(parsed_bytes.header.find("'shape': (2, 3, 4, 5)"), std::string::npos);
    EXPECT_EQ(parsed_bytes.data, std::vector<unsigned char>(bytes.begin(), bytes.end()));

    const std::vector<float> scalar = {42.0f};
    const ParsedNpy parsed_scalar = parse_npy(
        [&] {
            const std::vector<std::byte> encoded = encode_npy(scalar, {});
            const auto* first = reinterpret_cast<const unsigned char*>(encoded.data());
            return std::vector<unsigned char>(first, first + encoded.size());
        }());
    EXPECT_NE(parsed_scalar.header.find("'shape': ()"), std::string::npos);
    EXPECT_EQ(parsed_scalar.data_offset % 64, 0u);
}

TEST(Npy, HeaderPaddingHoldsForManyShapes) {
    // Each axis lengthens the dict by 3 characters, so 0..29 axes need 30 different paddings.
    for (std::size_t axes = 0; axes < 30; ++axes) {
        const std::vector<std::uint8_t> one(1);
        const std::vector<std::size_t> ones(axes, 1);
        const std::vector<std::byte> encoded = encode_npy(one, ones);
        const std::size_t header_length = static_cast<std::size_t>(encoded[8]) |
                                          (static_cast<std::size_t>(encoded[9]) << 8);
        EXPECT_EQ((10 + header_length) % 64, 0u) << axes << " axes";
        EXPECT_EQ(static_cast<char>(encoded[10 + header_length - 1]), '\n');
    }
}

TEST(Npy, RejectsShapeMismatch) {
    const std::vector<float> values(5);
    EXPECT_THROW((void)encode_npy(values, {2, 3}), std::invalid_argument);
}

TEST(Npy, MissingDirectoryThrowsAndLeavesNothing) {
    const TempDir dir;
    const fs::path missing = dir.path() / "missing";
    const std::vector<float> values(4);
    try {
        write_npy(missing / "values.npy", values, {4});
        FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find((missing / "values.npy").string()), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
    EXPECT_FALSE(fs::exists(missing));
    EXPECT_EQ(entry_count(dir.path()), 0u);
}

TEST(Png, WritesRgbAndRgbaWithSignature) {
    const TempDir dir;
    const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    for (const int channels : {3, 4}) {
        const int width = 5;
        const int height = 3;
        std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width * height * channels));
        for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<std::uint8_t>(i);
        const fs::path path = dir.path() / ("image" + std::to_string(channels) + ".png");
        write_png(path, pixels, width, height, channels);
        const std::vector<unsigned char> bytes = read_all(path);
        ASSERT_GT(bytes.size(), 8u + 25u);
        EXPECT_EQ(std::memcmp(bytes.data(), signature, 8), 0);
        // IHDR: width and height big-endian, bit depth 8, color type 2 (RGB) or 6 (RGBA).
        EXPECT_EQ(std::memcmp(bytes.data() + 12, "IHDR", 4), 0);
        EXPECT_EQ(bytes[19], width);
        EXPECT_EQ(bytes[23], height);
        EXPECT_EQ(bytes[24], 8);
        EXPECT_EQ(bytes[25], channels == 3 ? 2 : 6);
    }
    EXPECT_EQ(entry_count(dir.path()), 2u);
}

TEST(Png, RejectsWrongSizeAndMissingDirectory) {
    const TempDir dir;
    const std::vector<std::uint8_t> pixels(2 * 2 * 3);
    EXPECT_THROW(write_png(dir.path() / "a.png", pixels, 2, 2, 4), std::invalid_argument);
    EXPECT_THROW(write_png(dir.path() / "missing" / "a.png", pixels, 2, 2, 3),
                 std::runtime_error);
    EXPECT_EQ(entry_count(dir.path()), 0u);
}

}  // namespace
}  // namespace gridshadow
