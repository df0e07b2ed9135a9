#include "grid_file.hpp"

#include "empty_reach.hpp"
#include "list_clusters.hpp"

#include <array>
#include <cmath>

#include <fmt/format.h>

#include "atomic_file.hpp"
#include "byte_io.hpp"
#include "crc32.hpp"
#include "error.hpp"

namespace gridshadow {
namespace {

constexpr std::array<char, 8> kMagic = {'G', 'S', 'G', 'R', 'I', 'D', '\r', '\n'};
constexpr uint32_t kHeaderFieldBytes = 8 + 8 + 12 + 12 + 12 + 4 + 4 + 8 + 8 + 8;
constexpr std::size_t kSectionNameBytes = 16;
constexpr std::array<const char*, 5> kSectionNames = {"triangles", "casters", "cells", "subgrids",
                                                      "references"};
// The shader indexes triangles and cells with 32-bit signed integers.
constexpr uint64_t kMaxIndexable = 0x7FFFFFFFu;
constexpr int kMaxCoarseRes = 4096;

template <class F>
std::vector<std::byte> section_bytes(F&& fill) {
    ByteWriter w;
    fill(w);
    return std::move(w.bytes());
}

bool finite3(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

std::vector<std::byte> serialize_grid_scene(const GridScene& gs) {
    const auto& tris = gs.scene.triangles;
    const auto& g = gs.grid;
    std::array<std::vector<std::byte>, 5> sections = {
        section_bytes([&](ByteWriter& w) {
            for (const Triangle& t : tris)
                for (const glm::vec3& v : t) {
                    w.put(v.x);
                    w.put(v.y);
                    w.put(v.z);
                }
        }),
        section_bytes([&](ByteWriter& w) {
            for (uint8_t c : gs.scene.caster) w.put(c);
        }),
        section_bytes([&](ByteWriter& w) {
            for (const CellRecord& c : g.cells) {
                w.put(c.begin);
                w.put(c.count);
            }
        }),
        section_bytes([&](ByteWriter& w) {
            for (const SubgridRecord& s : g.subgrids) {
                w.put(s.origin.x);
                w.put(s.origin.y);
                w.put(s.origin.z);
                w.put(s.cells_begin);
                w.put(s.cell_size.x);
                w.put(s.cell_size.y);
                w.put(s.cell_size.z);
                w.put(s.resolution_packed);
                w.put(s.shared_begin);
                w.put(s.shared_count);
                w.put(s.unused[0]);
                w.put(s.unused[1]);
            }
        }),
        section_bytes([&](ByteWriter& w) {
            for (uint32_t r : g.references) w.put(r);
        }),
    };
    uint64_t casters = 0;
    for (uint8_t c : gs.scene.caster) casters += c != 0;

    ByteWriter w;
    for (char c : kMagic) w.put(static_cast<uint8_t>(c));
    w.put(kGridFileVersion);
    w.put(kHeaderFieldBytes);
    const std::size_t fields_at = w.size();
    w.put(static_cast<uint64_t>(tris.size()));
    w.put(casters);
    for (int a = 0; a < 3; ++a) w.put(g.coarse.origin[a]);
    for (int a = 0; a < 3; ++a) w.put(g.coarse.cell_size[a]);
    for (int a = 0; a < 3; ++a) w.put(static_cast<int32_t>(g.coarse.resolution[a]));
    w.put(g.delta);
    w.put(g.budget);
    w.put(static_cast<uint64_t>(g.cells.size()));
    w.put(static_cast<uint64_t>(g.subgrids.size()));
    w.put(static_cast<uint64_t>(g.references.size()));
    if (w.size() - fields_at != kHeaderFieldBytes) throw std::logic_error("gsg header size drift");
    w.put(static_cast<uint32_t>(sections.size()));
    const std::size_t table_bytes = sections.size() * (kSectionNameBytes + 8 + 8 + 4);
    uint64_t offset = w.size() + table_bytes + 4;
    for (std::size_t i = 0; i < sections.size(); ++i) {
        w.put_fixed_string(kSectionNames[i], kSectionNameBytes);
        w.put(offset);
        w.put(static_cast<uint64_t>(sections[i].size()));
        w.put(crc32(sections[i]));
        offset += sections[i].size();
    }
    w.put(crc32(w.bytes()));
    for (const auto& s : sections) w.put_bytes(s);
    return std::move(w.bytes());
}

GridScene parse_grid_scene(std::span<const std::byte> bytes, const std::string& name) {
    auto refuse = [&](const std::string& why) -> void {
        throw InputError(fmt::format("{}: {}", name, why));
    };
    ByteReader r(bytes);
    for (char c : kMagic) {
        uint8_t b = 0;
        if (!r.get(b)) refuse("not a .gsg file (too short for the magic)");
        if (b != static_cast<uint8_t>(c)) refuse("not a .gsg file (bad magic)");
    }
    uint32_t version = 0, field_bytes = 0;
    if (!r.get(version) || !r.get(field_bytes)) refuse("truncated header");
    if (version > kGridFileVersion)
        refuse(fmt::format("format version {} is newer than this reader (version {}); "
                           "rebuild gridshadow or re-run gridshadow-preprocess",
                           version, kGridFileVersion));
    if (version == 1)
        refuse("format version 1 predates shared lists and tight sub-grid boxes; rebuild it with "
               "gridshadow-preprocess");
    if (version != kGridFileVersion) refuse(fmt::format("unknown format version {}", version));
    if (field_bytes != kHeaderFieldBytes)
        refuse(fmt::format("header field size {} (expected {})", field_bytes, kHeaderFieldBytes));

    GridScene gs;
    auto& g = gs.grid;
    uint64_t n_tris = 0, n_casters = 0, n_cells = 0, n_subgrids = 0, n_refs = 0;
    bool ok = r.get(n_tris) && r.get(n_casters);
    for (int a = 0; a < 3; ++a) ok = ok && r.get(g.coarse.origin[a]);
    for (int a = 0; a < 3; ++a) ok = ok && r.get(g.coarse.cell_size[a]);
    for (int a = 0; a < 3; ++a) {
        int32_t v = 0;
        ok = ok && r.get(v);
        g.coarse.resolution[a] = v;
    }
    ok = ok && r.get(g.delta) && r.get(g.budget) && r.get(n_cells) && r.get(n_subgrids) &&
         r.get(n_refs);
    uint32_t n_sections = 0;
    ok = ok && r.get(n_sections);
    if (!ok) refuse("truncated header");
    if (n_sections != kSectionNames.size())
        refuse(fmt::format("{} sections (expected {})", n_sections, kSectionNames.size()));
    struct Entry {
        std::string name;
        uint64_t offset = 0, size = 0;
        uint32_t crc = 0;
    };
    std::array<Entry, 5> entries;
    for (auto& e : entries)
        if (!r.get_fixed_string(e.name, kSectionNameBytes) || !r.get(e.offset) || !r.get(e.size) ||
            !r.get(e.crc))
            refuse("truncated section table");
    const std::size_t header_end = r.position();
    uint32_t header_crc = 0;
    if (!r.get(header_crc)) refuse("truncated section table");
    if (crc32(bytes.first(header_end)) != header_crc) refuse("header checksum mismatch");

    // Sections: fixed names and order, contiguous, exactly filling the file.
    const std::array<uint64_t, 5> expected_sizes = {n_tris * 36, n_tris, n_cells * 8,
                                                    n_subgrids * sizeof(SubgridRecord), n_refs * 4};
    if (n_tris > kMaxIndexable || n_cells > kMaxIndexable || n_subgrids > kMaxIndexable ||
        n_refs > kMaxIndexable)
        refuse("a count exceeds 2^31-1, more than the shader can index");
    uint64_t expect_offset = header_end + 4;
    for (std::size_t i = 0; i < entries.size(); ++i) {
        const Entry& e = entries[i];
        if (e.name != kSectionNames[i])
            refuse(fmt::format("section {} is '{}' (expected '{}')", i, e.name, kSectionNames[i]));
        if (e.offset != expect_offset)
            refuse(fmt::format("section '{}' at offset {} (expected {})", e.name, e.offset,
                               expect_offset));
        if (e.size != expected_sizes[i])
            refuse(fmt::format("section '{}' is {} bytes but the header's counts need {}", e.name,
                               e.size, expected_sizes[i]));
        if (e.offset + e.size > bytes.size())
            refuse(fmt::format("truncated: section '{}' ends at byte {} but the file has {}",
                               e.name, e.offset + e.size, bytes.size()));
        if (crc32(bytes.subspan(e.offset, e.size)) != e.crc)
            refuse(fmt::format("section '{}' checksum mismatch", e.name));
        expect_offset = e.offset + e.size;
    }
    if (expect_offset != bytes.size())
        refuse(fmt::format("{} trailing bytes after the last section", bytes.size() - expect_offset));

    auto section = [&](std::size_t i) { return ByteReader(bytes.subspan(entries[i].offset, entries[i].size)); };
    {
        ByteReader s = section(0);
        gs.scene.triangles.resize(n_tris);
        for (Triangle& t : gs.scene.triangles)
            for (glm::vec3& v : t) (void)(s.get(v.x) && s.get(v.y) && s.get(v.z));
    }
    {
        ByteReader s = section(1);
        gs.scene.caster.resize(n_tris);
        for (uint8_t& c : gs.scene.caster) (void)s.get(c);
    }
    {
        ByteReader s = section(2);
        g.cells.resize(n_cells);
        for (CellRecord& c : g.cells) (void)(s.get(c.begin) && s.get(c.count));
    }
    {
        ByteReader s = section(3);
        g.subgrids.resize(n_subgrids);
        for (SubgridRecord& sg : g.subgrids)
            (void)(s.get(sg.origin.x) && s.get(sg.origin.y) && s.get(sg.origin.z) &&
                   s.get(sg.cells_begin) && s.get(sg.cell_size.x) && s.get(sg.cell_size.y) &&
                   s.get(sg.cell_size.z) && s.get(sg.resolution_packed) && s.get(sg.shared_begin) &&
                   s.get(sg.shared_count) && s.get(sg.unused[0]) && s.get(sg.unused[1]));
    }
    {
        ByteReader s = section(4);
        g.references.resize(n_refs);
        for (uint32_t& ref : g.references) (void)s.get(ref);
    }
    uint64_t casters = 0;
    for (uint8_t c : gs.scene.caster) casters += c != 0;
    if (casters != n_casters)
        refuse(fmt::format("header says {} casters but the flags have {}", n_casters, casters));
    if (const std::string why = validate_grid_scene(gs); !why.empty()) refuse(why);
    gs.grid.empty_reach = empty_reach_where_it_pays(gs.grid);
    // A grid the builder clustered comes back in the same order; an older file gets its clusters.
    cluster_lists(gs.grid, gs.scene);
    return gs;
}

std::string validate_grid_scene(const GridScene& gs) {
    const auto& tris = gs.scene.triangles;
    const auto& caster = gs.scene.caster;
    const auto& g = gs.grid;
    if (caster.size() != tris.size())
        return fmt::format("{} caster flags for {} triangles", caster.size(), tris.size());
    if (tris.size() > kMaxIndexable) return "more triangles than the shader can index";
    for (std::size_t i = 0; i < tris.size(); ++i) {
        for (const glm::vec3& v : tris[i]) {
            if (!finite3(v)) return fmt::format("triangle {} has a NaN or infinite coordinate", i);
            if (std::abs(v.x) > kMaxCoordinate || std::abs(v.y) > kMaxCoordinate ||
                std::abs(v.z) > kMaxCoordinate)
                return fmt::format("triangle {} has a coordinate beyond +-2^60", i);
        }
        if (caster[i] > 1) return fmt::format("caster flag of triangle {} is {}", i, caster[i]);
    }
    if (!finite3(g.coarse.origin) || !finite3(g.coarse.cell_size))
        return "grid origin or cell size is not finite";
    if (!(std::isfinite(g.delta) && g.delta >= 0.0f)) return "grid margin delta is not a finite value >= 0";
    for (int a = 0; a < 3; ++a) {
        if (!(g.coarse.cell_size[a] > 0.0f)) return fmt::format("coarse cell size {} is not positive", a);
        if (g.coarse.resolution[a] < 1 || g.coarse.resolution[a] > kMaxCoarseRes)
            return fmt::format("coarse resolution {} on axis {} is outside 1..{}",
                               g.coarse.resolution[a], a, kMaxCoarseRes);
    }
    const uint64_t n_coarse = g.coarse_cell_count();
    if (n_coarse > g.cells.size())
        return fmt::format("{} cells but the coarse level alone needs {}", g.cells.size(), n_coarse);
    const uint64_t n_refs = g.references.size();
    auto check_leaf = [&](const CellRecord& c, uint64_t i) -> std::string {
        if (static_cast<uint64_t>(c.begin) + c.count > n_refs)
            return fmt::format("cell {} lists references {}..{} but there are {}", i, c.begin,
                               static_cast<uint64_t>(c.begin) + c.count, n_refs);
        return {};
    };
    // Sub-grids are laid out in the order of the coarse cells that own them.
    uint64_t next_subgrid = 0;
    for (uint64_t i = 0; i < n_coarse; ++i) {
        const CellRecord& c = g.cells[i];
        if (c.count & kSubgridFlag) {
            if (c.count != kSubgridFlag) return fmt::format("coarse cell {} has a bad sub-grid flag", i);
            if (c.begin != next_subgrid)
                return fmt::format("coarse cell {} points to sub-grid {} (expected {})", i, c.begin,
                                   next_subgrid);
            if (c.begin >= g.subgrids.size())
                return fmt::format("coarse cell {} points to sub-grid {} of {}", i, c.begin,
                                   g.subgrids.size());
            ++next_subgrid;
        } else if (std::string why = check_leaf(c, i); !why.empty()) {
            return why;
        }
    }
    if (next_subgrid != g.subgrids.size())
        return fmt::format("{} sub-grids but coarse cells point to {}", g.subgrids.size(), next_subgrid);
    uint64_t next_cell = n_coarse;
    for (std::size_t s = 0; s < g.subgrids.size(); ++s) {
        const SubgridRecord& sg = g.subgrids[s];
        if (sg.resolution_packed >> (3 * kSubgridResBits))
            return fmt::format("sub-grid {} has stray resolution bits", s);
        const glm::ivec3 res = unpack_subgrid_resolution(sg.resolution_packed);
        if (res.x < 1 || res.y < 1 || res.z < 1)
            return fmt::format("sub-grid {} has a zero resolution", s);
        if (!finite3(sg.origin) || !finite3(sg.cell_size) || !(sg.cell_size.x > 0.0f) ||
            !(sg.cell_size.y > 0.0f) || !(sg.cell_size.z > 0.0f))
            return fmt::format("sub-grid {} has a bad origin or cell size", s);
        if (static_cast<uint64_t>(sg.shared_begin) + sg.shared_count > n_refs)
            return fmt::format("sub-grid {} shared list {}..{} but there are {} references", s,
                               sg.shared_begin, static_cast<uint64_t>(sg.shared_begin) + sg.shared_count,
                               n_refs);
        if (sg.unused[0] != 0 || sg.unused[1] != 0) return fmt::format("sub-grid {} has stray unused words", s);
        if (sg.cells_begin != next_cell)
            return fmt::format("sub-grid {} cells begin at {} (expected {})", s, sg.cells_begin,
                               next_cell);
        next_cell += static_cast<uint64_t>(res.x) * res.y * res.z;
        if (next_cell > g.cells.size())
            return fmt::format("sub-grid {} cells end at {} but there are {}", s, next_cell,
                               g.cells.size());
    }
    if (next_cell != g.cells.size())
        return fmt::format("{} cells but the levels account for {}", g.cells.size(), next_cell);
    for (uint64_t i = n_coarse; i < g.cells.size(); ++i) {
        if (g.cells[i].count & kSubgridFlag) return fmt::format("fine cell {} has a sub-grid flag", i);
        if (std::string why = check_leaf(g.cells[i], i); !why.empty()) return why;
    }
    for (uint64_t i = 0; i < n_refs; ++i) {
        const uint32_t t = g.references[i];
        if (t >= tris.size())
            return fmt::format("reference {} names triangle {} of {}", i, t, tris.size());
        if (!caster[t]) return fmt::format("reference {} names triangle {}, which casts no shadow", i, t);
    }
    return {};
}

std::size_t write_grid_file(const std::filesystem::path& path, const GridScene& gs) {
    if (std::string why = validate_grid_scene(gs); !why.empty())
        throw std::logic_error("refusing to write an invalid grid: " + why);
    const auto bytes = serialize_grid_scene(gs);
    write_file_atomically(path, bytes);
    return bytes.size();
}

GridScene read_grid_file(const std::filesystem::path& path) {
    const auto bytes = read_file_bytes(path, kMaxGridFileBytes);
    return parse_grid_scene(bytes, path.string());
}

}  // namespace gridshadow
