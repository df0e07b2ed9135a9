#include "npy.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "atomic_file.hpp"

namespace gridshadow {
namespace {

// The data is copied as the host stores it, and '<' promises little-endian.
static_assert(std::endian::native == std::endian::little, "npy writer assumes little-endian");

std::vector<std::byte> encode(std::string_view descr, const void* data, std::size_t count,
                              std::size_t element_size, const std::vector<std::size_t>& shape) {
    std::size_t elements = 1;
    std::string shape_text;
    bool overflow = false;
    for (const std::size_t extent : shape) {
        if (extent != 0 && elements > SIZE_MAX / extent) overflow = true;
        elements *= extent;
        shape_text += fmt::format("{}, ", extent);
    }
    // Python tuple syntax: "()" scalar, "(3,)" one axis, "(2, 3)" more.
    if (shape.size() > 1) shape_text.resize(shape_text.size() - 2);
    else if (shape.size() == 1) shape_text.pop_back();
    if (overflow || elements != count)
        throw std::invalid_argument(fmt::format(
            "npy: shape ({}) holds {} elements but {} were given", shape_text, elements, count));

    std::string header = fmt::format("{{'descr': '{}', 'fortran_order': False, 'shape': ({}), }}",
                                     descr, shape_text);
    constexpr std::size_t preamble = 10;  // magic (6) + version (2) + header length (2)
    const std::size_t unpadded = preamble + header.size() + 1;  // + '\n'
    header.append((64 - unpadded % 64) % 64, ' ');
    header += '\n';
    if (header.size() > 0xffff)
        throw std::invalid_argument("npy: header too long for format 1.0 (too many axes)");

    std::vector<std::byte> out(preamble + header.size() + count * element_size);
    const unsigned char magic[8] = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0};
    std::memcpy(out.data(), magic, sizeof magic);
    out[8] = static_cast<std::byte>(header.size() & 0xff);
    out[9] = static_cast<std::byte>(header.size() >> 8);
    std::memcpy(out.data() + preamble, header.data(), header.size());
    if (count > 0) std::memcpy(out.data() + preamble + header.size(), data, count * element_size);
    return out;
}

}  // namespace

std::vector<std::byte> encode_npy(std::span<const float> data,
                                  const std::vector<std::size_t>& shape) {
    return encode("<f4", data.data(), data.size(), sizeof(float), shape);
}

std::vector<std::byte> encode_npy(std::span<const std::int32_t> data,
                                  const std::vector<std::size_t>& shape) {
    return encode("<i4", data.data(), data.size(), sizeof(std::int32_t), shape);
}

std::vector<std::byte> encode_npy(std::span<const std::uint8_t> data,
                                  const std::vector<std::size_t>& shape) {
    return encode("|u1", data.data(), data.size(), sizeof(std::uint8_t), shape);
}

std::vector<std::byte> encode_npy(std::span<const std::uint32_t> data,
                                  const std::vector<std::size_t>& shape) {
    return encode("<u4", data.data(), data.size(), sizeof(std::uint32_t), shape);
}

void write_npy(const std::filesystem::path& path, std::span<const float> data,
               const std::vector<std::size_t>& shape) {
    write_file_atomically(path, encode_npy(data, shape));
}

void write_npy(const std::filesystem::path& path, std::span<const std::int32_t> data,
               const std::vector<std::size_t>& shape) {
    write_file_atomically(path, encode_npy(data, shape));
}

void write_npy(const std::filesystem::path& path, std::span<const std::uint8_t> data,
               const std::vector<std::size_t>& shape) {
    write_file_atomically(path, encode_npy(data, shape));
}

void write_npy(const std::filesystem::path& path, std::span<const std::uint32_t> data,
               const std::vector<std::size_t>& shape) {
    write_file_atomically(path, encode_npy(data, shape));
}

}  // namespace gridshadow
