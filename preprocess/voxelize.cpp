// The one translation unit of the grid builder that includes CGAL (each is slow to compile).
#include "voxelize.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Intersections_3/Bbox_3_Triangle_3.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace gridshadow {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

Kernel::Triangle_3 to_cgal(const Triangle& t) {
    auto p = [](const glm::vec3& v) { return Kernel::Point_3(v.x, v.y, v.z); };
    return {p(t[0]), p(t[1]), p(t[2])};
}

// Per axis, the box bounds of cell i: the same expressions as enlarged_cell_box.
double axis_lo(const GridLevel& l, int a, int i, float delta) {
    const float scaled = static_cast<float>(i) * l.cell_size[a];
    return static_cast<double>(l.origin[a] + scaled) - static_cast<double>(delta);
}
double axis_hi(const GridLevel& l, int a, int i, float delta) {
    const float scaled = static_cast<float>(i + 1) * l.cell_size[a];
    return static_cast<double>(l.origin[a] + scaled) + static_cast<double>(delta);
}

// The exact range of cells [first, last] on axis a whose enlarged extent overlaps [tlo, thi].
// Starts from an estimate, then corrects it with exact comparisons; empty if first > last. The
// estimate subtracts and adds delta, so the corrections usually confirm it at once.
void axis_range(const GridLevel& l, int a, float delta, double inv, double tlo, double thi,
                int& first, int& last) {
    const int res = l.resolution[a];
    const double origin = l.origin[a], d = delta;
    auto estimate = [&](double x) {
        const double f = std::floor((x - origin) * inv);
        return static_cast<int>(std::clamp(f, 0.0, static_cast<double>(res - 1)));
    };
    first = estimate(tlo - d);
    while (first > 0 && axis_hi(l, a, first - 1, delta) >= tlo) --first;
    while (first < res && axis_hi(l, a, first, delta) < tlo) ++first;
    last = estimate(thi + d);
    while (last < res - 1 && axis_lo(l, a, last + 1, delta) <= thi) ++last;
    while (last >= 0 && axis_lo(l, a, last, delta) > thi) --last;
}

// Certified plane rejection: the triangle's plane, evaluated in double with a rigorous bound on
// the rounding error, misses the box. Only a sure miss rejects; anything close goes to CGAL.
struct PlaneFilter {
    double a[3], n[3], n_abs[3];
    PlaneFilter() = default;
    explicit PlaneFilter(const Triangle& t) {
        double e1[3], e2[3];
        for (int i = 0; i < 3; ++i) {
            a[i] = t[0][i];
            e1[i] = static_cast<double>(t[1][i]) - a[i];
            e2[i] = static_cast<double>(t[2][i]) - a[i];
        }
        for (int i = 0; i < 3; ++i) {
            const int j = (i + 1) % 3, k = (i + 2) % 3;
            n[i] = e1[j] * e2[k] - e1[k] * e2[j];
            n_abs[i] = std::abs(e1[j] * e2[k]) + std::abs(e1[k] * e2[j]);
        }
    }
    [[nodiscard]] bool surely_misses(const Box3d& b) const {
        double s = 0.0, r = 0.0, mag = 0.0;
        for (int i = 0; i < 3; ++i) {
            const double c = 0.5 * (b.lo[i] + b.hi[i]) - a[i], h = 0.5 * (b.hi[i] - b.lo[i]);
            s += n[i] * c;
            r += std::abs(n[i]) * h;
            // |c| and h are at most this, and their rounding errors are bounded relative to it.
            mag += n_abs[i] * (std::abs(b.lo[i]) + std::abs(b.hi[i]) + std::abs(a[i]));
        }
        // Every rounding in n, c, h, s and r is at most ~16 units of 2^-53 relative to `mag`;
        // 2^-45 is 256 units, and the absolute term covers underflow.
        return std::abs(s) - r > mag * 0x1p-45 + 1e-290;  // ldexp(mag, -45), without the libm call
    }
};

struct Pair {
    uint32_t cell;
    uint32_t tri;
};

void bounds(const Triangle& t, double tlo[3], double thi[3]) {
    for (int a = 0; a < 3; ++a) {
        tlo[a] = std::min({t[0][a], t[1][a], t[2][a]});
        thi[a] = std::max({t[0][a], t[1][a], t[2][a]});
    }
}

CellRange cell_range(const GridLevel& l, float delta, const double inv[3], const Triangle& t) {
    double tlo[3], thi[3];
    bounds(t, tlo, thi);
    CellRange r{};
    for (int a = 0; a < 3; ++a) {
        axis_range(l, a, delta, inv[a], tlo[a], thi[a], r.first[a], r.last[a]);
        if (r.first[a] > r.last[a]) return CellRange{{1, 0, 0}, {0, 0, 0}};
    }
    return r;
}

// One triangle against cell boxes: the pre-filters in order, then CGAL. The plane and the CGAL
// triangle are built on first need (most triangles are decided by containment alone).
class PairTester {
public:
    PairTester(const Triangle& t, const AssignOptions& opt) : t_(t), opt_(opt) { bounds(t, tlo_, thi_); }

    bool overlaps(const Box3d& b, AssignCounters& c) {
        ++c.candidates;
        bool inside = opt_.prefilter_inside;
        for (int a = 0; a < 3 && inside; ++a) inside = tlo_[a] >= b.lo[a] && thi_[a] <= b.hi[a];
        if (inside) {
            ++c.accepted_inside;
            return true;
        }
        if (opt_.prefilter_vertex) {
            bool vertex_in = false;
            for (const glm::vec3& v : t_) {
                bool in = true;
                for (int a = 0; a < 3 && in; ++a) in = v[a] >= b.lo[a] && v[a] <= b.hi[a];
                vertex_in = vertex_in || in;
            }
            if (vertex_in) {
                ++c.accepted_vertex;
                return true;
            }
        }
        if (opt_.prefilter_plane) {
            if (!have_plane_) {
                plane_ = PlaneFilter(t_);
                have_plane_ = true;
            }
            if (plane_.surely_misses(b)) {
                ++c.rejected_plane;
                return false;
            }
        }
        if (!have_cgal_) {
            ct_ = to_cgal(t_);
            have_cgal_ = true;
        }
        ++c.exact_tests;
        const CGAL::Bbox_3 cb(b.lo[0], b.lo[1], b.lo[2], b.hi[0], b.hi[1], b.hi[2]);
        const bool hit = CGAL::do_intersect(ct_, cb);
        c.exact_accepted += hit;
        return hit;
    }

private:
    const Triangle& t_;
    const AssignOptions& opt_;
    double tlo_[3], thi_[3];
    bool have_plane_ = false, have_cgal_ = false;
    PlaneFilter plane_;
    Kernel::Triangle_3 ct_;
};

// The exact test of one triangle against the candidate cells of its range. The cell boxes are
// enlarged_cell_box's, built per axis as the loops advance.
void assign_one(const GridLevel& l, float delta, const Triangle& t, uint32_t id, const CellRange& r,
                const AssignOptions& opt, std::vector<Pair>& out, AssignCounters& c) {
    if (r.first[0] > r.last[0]) return;
    PairTester tester(t, opt);
    Box3d b;
    for (int k = r.first[2]; k <= r.last[2]; ++k) {
        b.lo[2] = axis_lo(l, 2, k, delta);
        b.hi[2] = axis_hi(l, 2, k, delta);
        for (int j = r.first[1]; j <= r.last[1]; ++j) {
            b.lo[1] = axis_lo(l, 1, j, delta);
            b.hi[1] = axis_hi(l, 1, j, delta);
            for (int i = r.first[0]; i <= r.last[0]; ++i) {
                const auto cell = static_cast<uint32_t>(cell_linear_index(l.resolution, {i, j, k}));
                b.lo[0] = axis_lo(l, 0, i, delta);
                b.hi[0] = axis_hi(l, 0, i, delta);
                if (tester.overlaps(b, c)) out.push_back({cell, id});
            }
        }
    }
}

// Runs body(b) for every block of kBlock triangles, in parallel where allowed.
constexpr std::size_t kBlock = 4096;
template <class Body>
void for_blocks(std::size_t n, bool parallel, Body&& body) {
    const std::size_t n_blocks = (n + kBlock - 1) / kBlock;
    if (parallel && n_blocks > 1) {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n_blocks),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t b = r.begin(); b != r.end(); ++b) body(b);
                          });
    } else {
        for (std::size_t b = 0; b < n_blocks; ++b) body(b);
    }
}

}  // namespace

AssignCounters& AssignCounters::operator+=(const AssignCounters& o) {
    candidates += o.candidates;
    accepted_inside += o.accepted_inside;
    accepted_vertex += o.accepted_vertex;
    rejected_plane += o.rejected_plane;
    exact_tests += o.exact_tests;
    exact_accepted += o.exact_accepted;
    return *this;
}

Box3d enlarged_cell_box(const GridLevel& level, glm::ivec3 ijk, float delta) {
    const glm::vec3 lo = cell_min_corner(level, ijk);
    const glm::vec3 hi = cell_min_corner(level, ijk + glm::ivec3(1));
    const double d = delta;
    return Box3d{{lo.x - d, lo.y - d, lo.z - d}, {hi.x + d, hi.y + d, hi.z + d}};
}

bool exact_triangle_box_overlap(const Triangle& t, const Box3d& b) {
    return CGAL::do_intersect(to_cgal(t),
                              CGAL::Bbox_3(b.lo[0], b.lo[1], b.lo[2], b.hi[0], b.hi[1], b.hi[2]));
}

uint64_t CellRange::cells() const {
    if (first[0] > last[0]) return 0;
    return static_cast<uint64_t>(last[0] - first[0] + 1) * static_cast<uint64_t>(last[1] - first[1] + 1) *
           static_cast<uint64_t>(last[2] - first[2] + 1);
}

CandidateRanges candidate_ranges(const GridLevel& level, float delta, std::span<const Triangle> tris,
                                 std::span<const uint32_t> ids, bool parallel) {
    CandidateRanges out;
    out.of.resize(ids.size());
    double inv[3];
    for (int a = 0; a < 3; ++a) inv[a] = 1.0 / static_cast<double>(level.cell_size[a]);
    for_blocks(ids.size(), parallel, [&](std::size_t b) {
        const std::size_t end = std::min(ids.size(), (b + 1) * kBlock);
        for (std::size_t i = b * kBlock; i < end; ++i) out.of[i] = cell_range(level, delta, inv, tris[ids[i]]);
    });
    for (const CellRange& r : out.of) out.pairs += r.cells();
    return out;
}

std::vector<uint32_t> candidates_per_cell(const GridLevel& level, const CandidateRanges& ranges) {
    std::vector<uint32_t> count(static_cast<std::size_t>(level.resolution.x) * level.resolution.y *
                                level.resolution.z);
    for (const CellRange& r : ranges.of) {
        if (r.first[0] > r.last[0]) continue;
        for (int k = r.first[2]; k <= r.last[2]; ++k)
            for (int j = r.first[1]; j <= r.last[1]; ++j) {
                const std::size_t row = cell_linear_index(level.resolution, {0, j, k});
                for (int i = r.first[0]; i <= r.last[0]; ++i) ++count[row + static_cast<std::size_t>(i)];
            }
    }
    return count;
}

std::vector<uint32_t> cell_list(const GridLevel& level, float delta, std::span<const Triangle> tris,
                                std::span<const uint32_t> ids, glm::ivec3 cell,
                                const AssignOptions& opt, AssignCounters& counters) {
    const Box3d b = enlarged_cell_box(level, cell, delta);
    std::vector<uint32_t> out;
    for (uint32_t id : ids)
        if (PairTester(tris[id], opt).overlaps(b, counters)) out.push_back(id);
    return out;
}

CellLists assign_triangles(const GridLevel& level, float delta, std::span<const Triangle> tris,
                           std::span<const uint32_t> ids, const CandidateRanges& ranges,
                           const AssignOptions& opt, AssignCounters& counters) {
    const std::size_t n_cells = static_cast<std::size_t>(level.resolution.x) *
                                level.resolution.y * level.resolution.z;
    // Fixed-size blocks, concatenated in order: the result does not depend on scheduling.
    const std::size_t n_blocks = (ids.size() + kBlock - 1) / kBlock;
    std::vector<std::vector<Pair>> pairs(n_blocks);
    std::vector<AssignCounters> block_counters(n_blocks);
    for_blocks(ids.size(), opt.parallel, [&](std::size_t b) {
        const std::size_t end = std::min(ids.size(), (b + 1) * kBlock);
        uint64_t bound = 0;  // the candidates bound the pairs: no regrowth while filling
        for (std::size_t i = b * kBlock; i < end; ++i) bound += ranges.of[i].cells();
        pairs[b].reserve(bound);
        for (std::size_t i = b * kBlock; i < end; ++i)
            assign_one(level, delta, tris[ids[i]], ids[i], ranges.of[i], opt, pairs[b],
                       block_counters[b]);
    });
    CellLists lists;
    lists.begin.assign(n_cells + 1, 0);
    std::size_t total = 0;
    for (std::size_t b = 0; b < n_blocks; ++b) {
        counters += block_counters[b];
        total += pairs[b].size();
        for (const Pair& p : pairs[b]) ++lists.begin[p.cell + 1];
    }
    // The offsets are 32-bit (as the shader's): refuse rather than wrap.
    if (total > UINT32_MAX)
        throw std::length_error("more than 2^32 triangle-cell pairs in one grid level");
    for (std::size_t c = 0; c < n_cells; ++c) lists.begin[c + 1] += lists.begin[c];
    lists.ids.resize(total);
    std::vector<uint32_t> fill(lists.begin.begin(), lists.begin.end() - 1);
    // Blocks in order and triangles in order within a block: ids ascend within each cell when
    // `ids` is ascending.
    for (const auto& block : pairs)
        for (const Pair& p : block) lists.ids[fill[p.cell]++] = p.tri;
    return lists;
}

}  // namespace gridshadow
