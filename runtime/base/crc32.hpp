#pragma once
#include <cstddef>
#include <cstdint>
#include <span>

namespace gridshadow {

/// CRC-32 (IEEE 802.3, the zlib/PNG polynomial). Kept here rather than pulling zlib in, because
/// runtime/ must build with GL, GLM and fmt alone (docs/design.md §1). Detects every 1-byte
/// change.
[[nodiscard]] uint32_t crc32(std::span<const std::byte> data, uint32_t crc = 0);

}  // namespace gridshadow
