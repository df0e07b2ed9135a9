#include "division_error.hpp"

#include <bit>
#include <cmath>

namespace gridshadow {

float DivisionError::perturbed(float a, float b, uint32_t site) const {
    float q = a / b;
    if (!std::isfinite(q)) return q;
    int n = ulps;
    if (mode == Mode::down) n = -ulps;
    if (mode == Mode::scattered) {
        // A 32-bit mix of the operands' bits and the site (splitmix-style), then [-ulps, ulps].
        uint64_t h = (uint64_t{std::bit_cast<uint32_t>(a)} << 32 | std::bit_cast<uint32_t>(b)) ^ (uint64_t{site} * 0x9e3779b97f4a7c15u);
        h ^= h >> 30;
        h *= 0xbf58476d1ce4e5b9u;
        h ^= h >> 27;
        h *= 0x94d049bb133111ebu;
        h ^= h >> 31;
        n = static_cast<int>(h % static_cast<uint64_t>(2 * ulps + 1)) - ulps;
    }
    for (; n > 0; --n) q = std::nextafter(q, INFINITY);
    for (; n < 0; ++n) q = std::nextafter(q, -INFINITY);
    return q;
}

}  // namespace gridshadow
