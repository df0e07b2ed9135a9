#pragma once
// Little-endian field-by-field serialization (docs/design.md §4: never sizeof(*this)).

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace gridshadow {

static_assert(std::endian::native == std::endian::little,
              "gridshadow serializes by memcpy of scalars and assumes a little-endian host");

/// Appends scalars as little-endian bytes.
class ByteWriter {
public:
    template <class T>
        requires std::is_arithmetic_v<T>
    void put(T v) {
        const auto at = bytes_.size();
        bytes_.resize(at + sizeof(T));
        std::memcpy(bytes_.data() + at, &v, sizeof(T));
    }
    void put_bytes(std::span<const std::byte> b) { bytes_.insert(bytes_.end(), b.begin(), b.end()); }
    /// `s` NUL-padded (or cut) to exactly `width` bytes.
    void put_fixed_string(const std::string& s, std::size_t width) {
        for (std::size_t i = 0; i < width; ++i)
            put<uint8_t>(i < s.size() ? static_cast<uint8_t>(s[i]) : 0);
    }
    /// Overwrites a previously written scalar at byte offset `at`.
    template <class T>
    void patch(std::size_t at, T v) {
        std::memcpy(bytes_.data() + at, &v, sizeof(T));
    }
    [[nodiscard]] std::size_t size() const { return bytes_.size(); }
    [[nodiscard]] const std::vector<std::byte>& bytes() const { return bytes_; }
    std::vector<std::byte>& bytes() { return bytes_; }

private:
    std::vector<std::byte> bytes_;
};

/// Reads little-endian scalars from a span; every read is bounds-checked and reports failure
/// through ok() instead of reading past the end.
class ByteReader {
public:
    explicit ByteReader(std::span<const std::byte> bytes) : bytes_(bytes) {}
    template <class T>
        requires std::is_arithmetic_v<T>
    [[nodiscard]] bool get(T& v) {
        if (bytes_.size() - pos_ < sizeof(T)) return ok_ = false;
        std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
        pos_ += sizeof(T);
        return true;
    }
    [[nodiscard]] bool get_fixed_string(std::string& s, std::size_t width) {
        if (bytes_.size() - pos_ < width) return ok_ = false;
        s.clear();
        for (std::size_t i = 0; i < width; ++i) {
            const char c = static_cast<char>(bytes_[pos_ + i]);
            if (c == '\0') break;
            s.push_back(c);
        }
        pos_ += width;
        return true;
    }
    [[nodiscard]] std::size_t position() const { return pos_; }
    [[nodiscard]] bool ok() const { return ok_; }

private:
    std::span<const std::byte> bytes_;
    std::size_t pos_ = 0;
    bool ok_ = true;
};

}  // namespace gridshadow
