#include "grid_builder.hpp"

#include "empty_reach.hpp"
#include "list_clusters.hpp"
#include "refinement_step.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>
#include <utility>

#include <fmt/format.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <tbb/parallel_for.h>

namespace gridshadow {
namespace {

// Planned bytes per cell: its list offset and fill cursor while assigning, its record, and the
// record twice more while the file is serialized.
constexpr uint64_t kPlannedBytesPerCell = 4 + 4 + 8 + 2 * 8;
// Planned bytes per (triangle, cell) pair: the pair, its cell-list entry, the reference, and the
// reference twice more while the file is serialized.
constexpr uint64_t kPlannedBytesPerPair = 8 + 4 + 4 + 2 * 4;
// The shader indexes cells and references with 32-bit signed integers (as the .gsg reader).
constexpr uint64_t kMaxReferences = 0x7FFFFFFFu;

struct FineResult {
    std::vector<uint32_t> shared;  ///< triangles spanning the coarse cell, tested once per visit
    GridLevel level;
    CellLists lists;
    AssignCounters counters;
    SubgridStop stop = SubgridStop::budget_met;
    std::size_t steps = 0;
    std::size_t probed_steps = 0;
};

// The triangle's bounding box clipped to [lo, hi] (empty where lo > hi on some axis).
void clipped_bounds(const Triangle& t, glm::vec3 lo, glm::vec3 hi, glm::vec3& tlo, glm::vec3& thi) {
    for (int a = 0; a < 3; ++a) {
        tlo[a] = std::max(std::min({t[0][a], t[1][a], t[2][a]}), lo[a]);
        thi[a] = std::min(std::max({t[0][a], t[1][a], t[2][a]}), hi[a]);
    }
}

// A triangle spans a coarse cell when its bounding box, clipped to the cell, covers at least
// half the cell on two axes (a floor, a wall): in a sub-grid it would fill a whole layer of fine
// cells and stretch the sub-grid's box over the cell. The widest ones, at most half the budget,
// go to the shared list instead.
std::vector<uint32_t> spanning_triangles(std::span<const Triangle> tris, std::span<const uint32_t> ids,
                                         glm::vec3 lo, glm::vec3 hi, uint32_t budget) {
    std::vector<std::pair<float, uint32_t>> wide;  // (covered fraction of the cell's area, id)
    for (uint32_t id : ids) {
        glm::vec3 tlo, thi;
        clipped_bounds(tris[id], lo, hi, tlo, thi);
        float cover[3];
        for (int a = 0; a < 3; ++a) cover[a] = thi[a] > tlo[a] ? (thi[a] - tlo[a]) / (hi[a] - lo[a]) : 0.0f;
        std::sort(cover, cover + 3);
        if (cover[1] >= 0.5f) wide.emplace_back(cover[1] * cover[2], id);
    }
    std::stable_sort(wide.begin(), wide.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    if (wide.size() > budget / 2) wide.resize(budget / 2);
    std::vector<uint32_t> out;
    for (const auto& w : wide) out.push_back(w.second);
    std::sort(out.begin(), out.end());
    return out;
}

// The box the fine cells tile: the triangles' bounding boxes clipped to the coarse cell [lo, hi]
// enlarged by delta (the region a whole-cell sub-grid's enlarged fine cells covered), widened by
// 2 delta (so a segment's float clip against it cannot miss geometry near its faces,
// docs/design.md §2 C2) and clipped to the cell. The fine cells, enlarged by delta, then cover
// every listed triangle's part of the enlarged cell. The whole cell if the box degenerates.
void tight_box(std::span<const Triangle> tris, std::span<const uint32_t> ids, glm::vec3 lo,
               glm::vec3 hi, float delta, glm::vec3& box_lo, glm::vec3& box_hi) {
    glm::vec3 clo(INFINITY), chi(-INFINITY);
    for (uint32_t id : ids) {
        glm::vec3 tlo, thi;
        clipped_bounds(tris[id], lo - delta, hi + delta, tlo, thi);
        if (glm::any(glm::greaterThan(tlo, thi))) continue;  // only in the margin outside the cell
        clo = glm::min(clo, tlo);
        chi = glm::max(chi, thi);
    }
    box_lo = lo;
    box_hi = hi;
    for (int a = 0; a < 3; ++a) {
        const float l = std::max(clo[a] - 2.0f * delta, lo[a]), h = std::min(chi[a] + 2.0f * delta, hi[a]);
        if (!(h > l)) return;
        box_lo[a] = l;
        box_hi[a] = h;
    }
}

// `coarse_bytes` is what the build already holds; each refinement step must fit in what the
// memory limit leaves beside it (a check of the step alone, so the outcome does not depend on
// which sub-grids other threads are building at the time).
FineResult build_fine(const GridLevel& coarse, glm::ivec3 ci, std::span<const Triangle> tris,
                      std::span<const uint32_t> all_ids, float delta, const BuildOptions& opt,
                      uint64_t coarse_bytes) {
    const glm::vec3 cell_lo = cell_min_corner(coarse, ci);
    const glm::vec3 cell_hi = cell_min_corner(coarse, ci + glm::ivec3(1));
    FineResult r;
    r.shared = spanning_triangles(tris, all_ids, cell_lo, cell_hi, opt.budget);
    std::vector<uint32_t> rest;
    for (uint32_t id : all_ids)
        if (!std::binary_search(r.shared.begin(), r.shared.end(), id)) rest.push_back(id);
    const std::span<const uint32_t> ids = rest;
    glm::vec3 lo, hi;
    tight_box(tris, ids, cell_lo, cell_hi, delta, lo, hi);
    const glm::vec3 extent = hi - lo;
    AssignOptions serial = opt.assign;
    serial.parallel = false;  // sub-grids themselves are built in parallel
    double scale = 1.0;
    glm::ivec3 prev_res(0);
    CandidateRanges ranges;
    // Per axis, the most cells whose size stays at min_fine_cell_margins margins or more.
    glm::ivec3 cap;
    for (int a = 0; a < 3; ++a)
        cap[a] = static_cast<int>(std::clamp(std::floor(static_cast<double>(extent[a]) / (opt.min_fine_cell_margins * delta)),
                                             1.0, static_cast<double>(opt.max_fine_resolution)));
    // The level's lists are built once, when the refinement stops there; the steps before decide
    // from the probe alone.
    auto finish = [&](SubgridStop stop) {
        r.stop = stop;
        r.counters = AssignCounters{};
        r.lists = assign_triangles(r.level, delta, tris, ids, ranges, serial, r.counters);
        return std::move(r);
    };
    for (int unchanged = 0;;) {
        // The fine cell size as the density rule gives it for the whole coarse cell; the box is
        // tiled with cells of (about) that size. Sizing by the box itself would make cells finer
        // wherever the box is smaller than the cell, for no budget's sake (more references and
        // exact tests; measured: docs/performance.md).
        const double density = opt.fine_density * scale * scale * scale;
        const glm::ivec3 whole = density_resolution(cell_hi - cell_lo, static_cast<double>(ids.size()),
                                                    density, kMaxSubgridRes);
        glm::ivec3 res;
        for (int a = 0; a < 3; ++a) {
            const double cells = std::ceil(static_cast<double>(extent[a]) / (cell_hi[a] - cell_lo[a]) * whole[a] - 1e-9);
            res[a] = static_cast<int>(std::clamp(cells, 1.0, static_cast<double>(cap[a])));
        }
        scale *= opt.refine_factor;
        if (res == prev_res) {  // rounding left it unchanged: grow further
            // A box far thinner than its cell on some axis, every other axis at the cap: it
            // can no longer change.
            if (++unchanged > 64) return finish(res == cap && cap != glm::ivec3(opt.max_fine_resolution)
                                                    ? SubgridStop::margin_cap
                                                    : SubgridStop::resolution_cap);
            continue;
        }
        unchanged = 0;
        const double cells = static_cast<double>(res.x) * res.y * res.z;
        if (r.steps > 0 && cells > opt.max_fine_cells_per_triangle * static_cast<double>(ids.size()))
            return finish(SubgridStop::memory_cap);  // keep the last resolution that fitted
        prev_res = res;
        r.level.origin = lo;
        r.level.resolution = res;
        for (int a = 0; a < 3; ++a) r.level.cell_size[a] = extent[a] / static_cast<float>(res[a]);
        ranges = candidate_ranges(r.level, delta, tris, ids, false);
        check_memory_limit(
            "building a sub-grid",
            coarse_bytes + ids.size() * kCandidateRangeBytes +
                static_cast<uint64_t>(cells) * kPlannedBytesPerCell + ranges.pairs * kPlannedBytesPerPair,
            opt.max_memory_bytes,
            fmt::format(" ({}x{}x{} fine cells, {} candidate triangle-cell pairs)", res.x, res.y,
                        res.z, ranges.pairs));
        ++r.steps;
        const StepVerdict v = opt.probe_refinement
                                  ? probe_step(r.level, delta, tris, ids, ranges, opt.budget, serial)
                                  : assess_step(r.level, delta, tris, ids, ranges, opt.budget, serial);
        if (!v.over) return finish(SubgridStop::budget_met);
        if (!v.refine) return finish(SubgridStop::point_singular);
        if (res == glm::ivec3(opt.max_fine_resolution)) return finish(SubgridStop::resolution_cap);
        if (res == cap) return finish(SubgridStop::margin_cap);
        r.probed_steps += opt.probe_refinement;
    }
}

OverBudgetCell describe(std::span<const Triangle> tris, std::span<const uint32_t> cell_ids,
                        const Box3d& box) {
    OverBudgetCell o;
    o.triangles = static_cast<uint32_t>(cell_ids.size());
    o.box_min = glm::vec3(box.lo[0], box.lo[1], box.lo[2]);
    o.box_max = glm::vec3(box.hi[0], box.hi[1], box.hi[2]);
    std::map<std::tuple<float, float, float>, uint32_t> seen;
    for (uint32_t id : cell_ids)
        for (const glm::vec3& v : tris[id]) {
            // Count each triangle once per position, even if two of its corners coincide.
            const auto key = std::make_tuple(v.x, v.y, v.z);
            bool first = true;
            for (const glm::vec3& w : tris[id]) {
                if (&w == &v) break;
                if (w == v) first = false;
            }
            if (!first) continue;
            const uint32_t n = ++seen[key];
            if (n > o.shared_vertex_triangles) {
                o.shared_vertex_triangles = n;
                o.shared_vertex = v;
            }
        }
    return o;
}

std::string fmt_reason(const OverBudgetCell& o, int cap, double cells_per_triangle, double cell_margins, bool at_cap) {
    if (o.shared_vertex_triangles == o.triangles)
        return fmt::format("all {} triangles meet at one point: subdivision cannot separate them",
                           o.triangles);
    return fmt::format("resolution, memory or margin cap reached{} (max {}^3, {} cells per triangle, cells of {} "
                       "margins or more); {} of its {} triangles meet at one point",
                       at_cap ? "" : " (sub-grid stopped early)", cap, cells_per_triangle, cell_margins,
                       o.shared_vertex_triangles, o.triangles);
}

}  // namespace


float grid_margin(glm::vec3 lo, glm::vec3 hi) {
    float magnitude = 0.0f;
    for (int a = 0; a < 3; ++a) magnitude = std::max({magnitude, std::abs(lo[a]), std::abs(hi[a])});
    const float diag = glm::length(hi - lo);
    // 2^-18 relative: 32 float ulps of the largest coordinate plus the extent, several times the
    // few ulps by which the shader's DDA positions can miss a cell plane (docs/design.md §2 C2).
    return std::ldexp(magnitude + diag, -18);
}

glm::ivec3 density_resolution(glm::vec3 extent, double n, double density, int max_res) {
    glm::ivec3 res(1);
    bool fixed[3] = {false, false, false};
    for (int pass = 0; pass < 3; ++pass) {
        double volume = 1.0;
        int free_axes = 0;
        double cells = std::max(1.0, density * n);
        for (int a = 0; a < 3; ++a) {
            if (fixed[a]) continue;
            volume *= extent[a];
            ++free_axes;
        }
        if (free_axes == 0 || !(volume > 0.0)) break;
        const double k = std::pow(cells / volume, 1.0 / free_axes);
        bool changed = false;
        for (int a = 0; a < 3; ++a) {
            if (fixed[a]) continue;
            const double r = extent[a] * k;
            if (!(r >= 1.0)) {  // NaN too (a zero or infinite extent): one cell on that axis
                fixed[a] = true;
                res[a] = 1;
                changed = true;
            } else {
                res[a] = static_cast<int>(std::min(std::round(r), static_cast<double>(max_res)));
            }
        }
        if (!changed) break;
    }
    return glm::clamp(res, glm::ivec3(1), glm::ivec3(max_res));
}

TwoLevelGrid build_grid(const SceneGeometry& scene, const BuildOptions& opt, BuildReport& report) {
    if (opt.budget < 1) throw std::invalid_argument("budget must be at least 1");
    if (opt.max_fine_resolution < 1 || opt.max_fine_resolution > kMaxSubgridRes)
        throw std::invalid_argument("max fine resolution must be in 1..1023");
    if (!(opt.min_fine_cell_margins >= 0.0) || !std::isfinite(opt.min_fine_cell_margins))
        throw std::invalid_argument("the smallest fine cell must be a finite number of margins, 0 or more");
    const auto t0 = std::chrono::steady_clock::now();
    const std::span<const Triangle> tris = scene.triangles;
    std::vector<uint32_t> casters;
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (std::size_t i = 0; i < tris.size(); ++i) {
        if (!scene.caster[i]) continue;
        casters.push_back(static_cast<uint32_t>(i));
        for (const glm::vec3& v : tris[i]) {
            lo = glm::min(lo, v);
            hi = glm::max(hi, v);
        }
    }
    TwoLevelGrid grid;
    grid.budget = opt.budget;
    if (casters.empty()) {  // nothing casts: one empty cell, never traversed
        grid.cells.push_back({0, 0});
        if (opt.empty_reach) grid.empty_reach = empty_reach_where_it_pays(grid);
        report.seconds = 0.0;
        return grid;
    }
    const float delta = opt.margin_scale * grid_margin(lo, hi);
    grid.delta = delta;
    const float diag = glm::length(hi - lo);
    glm::vec3 extent;
    for (int a = 0; a < 3; ++a) {
        // Flat scenes still get a box with volume; the pad keeps geometry off the outer planes.
        float pad = 2.0f * delta;
        if (hi[a] - lo[a] < 1e-3f * diag) pad += 0.5e-3f * diag;
        grid.coarse.origin[a] = lo[a] - pad;
        extent[a] = (hi[a] + pad) - grid.coarse.origin[a];
    }
    const auto n = static_cast<double>(casters.size());
    glm::ivec3 res;
    if (opt.uniform_resolution > 0) {
        res = glm::ivec3(opt.uniform_resolution);
    } else if (casters.size() <= opt.budget) {
        res = glm::ivec3(1);  // the whole scene fits the budget: one coarse cell (split below unless tiny)
    } else {
        res = density_resolution(extent, n, opt.coarse_density, opt.max_coarse_resolution);
    }
    for (int a = 0; a < 3; ++a)
        if (opt.coarse_resolution[a] > 0) res[a] = opt.coarse_resolution[a];
    grid.coarse.resolution = res;
    for (int a = 0; a < 3; ++a) grid.coarse.cell_size[a] = extent[a] / static_cast<float>(res[a]);

    // Plan the memory before allocating any of it.
    const std::size_t n_coarse = grid.coarse_cell_count();
    const uint64_t scene_bytes = tris.size() * (sizeof(Triangle) + 1);
    CandidateRanges ranges =
        candidate_ranges(grid.coarse, coarse_margin(delta), tris, casters, opt.assign.parallel);
    const uint64_t candidates = ranges.pairs;
    check_memory_limit("building the grid",
                       scene_bytes + casters.size() * kCandidateRangeBytes +
                           n_coarse * kPlannedBytesPerCell + candidates * kPlannedBytesPerPair,
                       opt.max_memory_bytes,
                       fmt::format(" ({}x{}x{} coarse cells, {} candidate triangle-cell pairs)", res.x,
                                   res.y, res.z, candidates));

    const CellLists coarse = assign_triangles(grid.coarse, coarse_margin(delta), tris, casters,
                                              ranges, opt.assign, report.coarse_counters);
    ranges = CandidateRanges{};
    const uint64_t coarse_bytes = scene_bytes + n_coarse * kPlannedBytesPerCell +
                                  coarse.ids.size() * kPlannedBytesPerPair;
    const uint64_t fine_allowance =
        opt.max_memory_bytes > coarse_bytes ? opt.max_memory_bytes - coarse_bytes : 0;
    std::atomic<uint64_t> fine_bytes{0};
    if (opt.progress) opt.progress(0.1);
    const auto t_coarse = std::chrono::steady_clock::now();
    report.coarse_seconds = std::chrono::duration<double>(t_coarse - t0).count();

    std::vector<std::size_t> split;  // coarse cells that get a sub-grid
    if (opt.uniform_resolution <= 0)
        for (std::size_t c = 0; c < n_coarse; ++c)
            if (coarse.count(c) > opt.budget || (n_coarse == 1 && coarse.count(c) > kOneCellMaxCasters))
                split.push_back(c);
    auto coarse_ijk = [&](std::size_t c) {
        return glm::ivec3(static_cast<int>(c % res.x), static_cast<int>((c / res.x) % res.y),
                          static_cast<int>(c / (static_cast<std::size_t>(res.x) * res.y)));
    };
    std::vector<FineResult> fine(split.size());
    std::atomic<std::size_t> done{0};
    tbb::parallel_for(std::size_t{0}, split.size(), [&](std::size_t s) {
        const std::size_t c = split[s];
        const std::span<const uint32_t> ids(coarse.ids.data() + coarse.begin[c], coarse.count(c));
        fine[s] = build_fine(grid.coarse, coarse_ijk(c), tris, ids, delta, opt, coarse_bytes);
        // The running total only grows, so whether it passes the allowance does not depend on
        // the order the sub-grids finish in: the outcome is deterministic.
        const uint64_t mine = (fine[s].lists.begin.size() - 1) * kPlannedBytesPerCell +
                              fine[s].lists.ids.size() * kPlannedBytesPerPair;
        if (fine_bytes += mine; fine_bytes > fine_allowance)
            throw MemoryLimitError(memory_limit_message(
                "building the sub-grids", coarse_bytes + fine_allowance + 1, opt.max_memory_bytes,
                fmt::format(" (more than the {} MiB the coarse level leaves)", fine_allowance / kMiB)));
        if (opt.progress) opt.progress(0.1 + 0.9 * static_cast<double>(++done) / split.size());
    });

    const auto t_fine = std::chrono::steady_clock::now();
    report.subgrid_seconds = std::chrono::duration<double>(t_fine - t_coarse).count();
    // Assemble in coarse-cell order; each leaf's references are contiguous. Sized first: growing
    // a vector of millions of references by doubling copies it over and over.
    std::size_t total_refs = 0, total_cells = n_coarse;
    for (std::size_t c = 0, next = 0; c < n_coarse; ++c) {
        if (next < split.size() && split[next] == c) { ++next; continue; }
        total_refs += coarse.count(c);
    }
    for (const FineResult& f : fine) {
        total_refs += f.shared.size() + f.lists.ids.size();
        total_cells += f.lists.begin.size() - 1;
    }
    grid.references.reserve(total_refs);
    grid.cells.reserve(total_cells);
    grid.cells.resize(n_coarse);
    std::size_t next_split = 0;
    std::vector<OverBudgetCell> over;
    for (std::size_t c = 0; c < n_coarse; ++c) {
        if (next_split < split.size() && split[next_split] == c) {
            grid.cells[c] = {static_cast<uint32_t>(next_split), kSubgridFlag};
            ++next_split;
            continue;
        }
        const uint32_t count = coarse.count(c);
        grid.cells[c] = {static_cast<uint32_t>(grid.references.size()), count};
        const auto first = coarse.ids.begin() + coarse.begin[c];
        grid.references.insert(grid.references.end(), first, first + count);
        if (count > opt.budget) {
            ++report.over_budget_voxels;
            OverBudgetCell o = describe(tris, {&*first, count},
                                        enlarged_cell_box(grid.coarse, coarse_ijk(c), coarse_margin(delta)));
            o.coarse_cell = coarse_ijk(c);
            o.reason = "uniform grid: no sub-grids";
            over.push_back(o);
        }
    }
    for (std::size_t s = 0; s < split.size(); ++s) {
        const FineResult& f = fine[s];
        report.fine_counters += f.counters;
        report.refinement_steps += f.steps;
        report.probed_steps += f.probed_steps;
        report.subgrid_stops.push_back(f.stop);
        report.subgrids_at_cap +=
            f.stop == SubgridStop::resolution_cap || f.stop == SubgridStop::memory_cap || f.stop == SubgridStop::margin_cap;
        report.subgrids_point_singular += f.stop == SubgridStop::point_singular;
        SubgridRecord rec{};
        rec.origin = f.level.origin;
        rec.cell_size = f.level.cell_size;
        rec.cells_begin = static_cast<uint32_t>(grid.cells.size());
        rec.resolution_packed = pack_subgrid_resolution(f.level.resolution);
        rec.shared_begin = static_cast<uint32_t>(grid.references.size());
        rec.shared_count = static_cast<uint32_t>(f.shared.size());
        grid.references.insert(grid.references.end(), f.shared.begin(), f.shared.end());
        grid.subgrids.push_back(rec);
        const std::size_t n_fine = f.lists.begin.size() - 1;
        for (std::size_t fc = 0; fc < n_fine; ++fc) {
            const uint32_t count = f.lists.count(fc);
            grid.cells.push_back({static_cast<uint32_t>(grid.references.size()), count});
            const auto first = f.lists.ids.begin() + f.lists.begin[fc];
            grid.references.insert(grid.references.end(), first, first + count);
            if (count <= opt.budget) continue;
            ++report.over_budget_voxels;
            const glm::ivec3 fr = f.level.resolution;
            const glm::ivec3 fijk(static_cast<int>(fc % fr.x), static_cast<int>((fc / fr.x) % fr.y),
                                  static_cast<int>(fc / (static_cast<std::size_t>(fr.x) * fr.y)));
            OverBudgetCell o = describe(tris, {&*first, count}, enlarged_cell_box(f.level, fijk, delta));
            o.coarse_cell = coarse_ijk(split[s]);
            o.subgrid = static_cast<int>(s);
            o.fine_cell = fijk;
            o.reason = fmt_reason(o, opt.max_fine_resolution, opt.max_fine_cells_per_triangle, opt.min_fine_cell_margins,
                                  f.stop != SubgridStop::point_singular);
            over.push_back(o);
        }
    }
    if (grid.references.size() > kMaxReferences || grid.cells.size() > kMaxReferences)
        throw std::length_error(fmt::format(
            "the grid has {} cells and {} references, more than the shader can index (2^31-1); "
            "use a larger --budget or lower densities",
            grid.cells.size(), grid.references.size()));
    std::stable_sort(over.begin(), over.end(),
                     [](const OverBudgetCell& a, const OverBudgetCell& b) { return a.triangles > b.triangles; });
    if (over.size() > 8) over.resize(8);
    report.worst = std::move(over);
    cluster_lists(grid, scene);
    if (opt.empty_reach) grid.empty_reach = empty_reach_where_it_pays(grid);
    const auto t_end = std::chrono::steady_clock::now();
    report.assembly_seconds = std::chrono::duration<double>(t_end - t_fine).count();
    report.seconds = std::chrono::duration<double>(t_end - t0).count();
    return grid;
}

}  // namespace gridshadow
