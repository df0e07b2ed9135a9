#pragma once
// A model of a driver whose division is not correctly rounded (docs/design.md §2 C6): NVIDIA's
// GLSL division is accurate to ~2.5 ulp even under `precise`, and 1/x may be an approximate
// reciprocal. The CPU mirror of the walk routes every quotient it computes through this model, so
// the walk's coverage and the watertight test can be proven under that error without a GPU.

#include <cstdint>

namespace gridshadow {

struct DivisionError {
    enum class Mode : uint8_t {
        up,         ///< every quotient `ulps` ulps towards +infinity
        down,       ///< every quotient `ulps` ulps towards -infinity
        scattered,  ///< each quotient moved by an amount in [-ulps, ulps] fixed by its operands and
                    ///< call site (a deterministic divider: the same inputs, the same result)
    };
    int ulps = 0;  ///< 0: correctly rounded, as llvmpipe's precise arithmetic
    Mode mode = Mode::scattered;

    /// a / b as the modelled driver computes it at call site `site`.
    [[nodiscard]] float divide(float a, float b, uint32_t site) const { return ulps == 0 ? a / b : perturbed(a, b, site); }

private:
    [[nodiscard]] float perturbed(float a, float b, uint32_t site) const;
};

}  // namespace gridshadow
