#include "mesh_scan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "error.hpp"

// Each parser below follows the matching OpenMesh 9 reader (src/OpenMesh/Core/IO/reader/*.cc)
// step by step where that decides how the bytes are read, and is stricter than the file format
// where that reader would go wrong without saying so.

namespace gridshadow {
namespace {

using std::string_view;

constexpr std::size_t kNone = std::string_view::npos;
constexpr std::int64_t kMaxU32 = std::numeric_limits<std::uint32_t>::max();

// ---- The file and its errors ---------------------------------------------------------------

struct Source {
    std::string path;  // as given, for messages
    string_view data;  // the whole file

    [[noreturn]] void fail(string_view reason) const {
        throw InputError(fmt::format("{}: {}", path, reason));
    }
    [[noreturn]] void fail_at(std::size_t line, string_view reason) const {
        throw InputError(fmt::format("{}: line {}: {}", path, line, reason));
    }
};

// The whole file, refused with the same messages the scan gives (path, reason).
std::string read_whole_file(const std::filesystem::path& path) {
    const Source src{path.string(), {}};
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (status.type() == std::filesystem::file_type::not_found) src.fail("no such file");
    if (ec) src.fail(fmt::format("cannot access the file ({})", ec.message()));
    if (!std::filesystem::is_regular_file(status)) src.fail("not a regular file");
    const auto size = std::filesystem::file_size(path, ec);
    if (ec) src.fail(fmt::format("cannot read the file size ({})", ec.message()));
    if (size == 0) src.fail("empty file");
    std::ifstream in(path, std::ios::binary);
    if (!in) src.fail("cannot open the file");
    std::string data;
    try {
        data.resize(size);
    } catch (const std::exception&) {
        src.fail("file too large to read into memory");
    }
    in.read(data.data(), static_cast<std::streamsize>(size));
    if (static_cast<std::uintmax_t>(in.gcount()) != size) src.fail("read error");
    return data;
}

// A token for a one-line message.
std::string shown(string_view token) {
    std::string s(token.substr(0, 40));
    for (char& c : s)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
    if (token.size() > 40) s += "...";
    return s;
}

// ---- Text ------------------------------------------------------------------------------------

// The characters `istream >> x` skips in the "C" locale.
constexpr bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r';
}

string_view trim(string_view s) {
    while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
    return s;
}

void split(string_view line, std::vector<string_view>& tokens) {
    tokens.clear();
    std::size_t i = 0;
    while (true) {
        while (i < line.size() && is_space(line[i])) ++i;
        if (i == line.size()) return;
        const std::size_t start = i;
        while (i < line.size() && !is_space(line[i])) ++i;
        tokens.push_back(line.substr(start, i - start));
    }
}

std::string lower(string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

// Lines as std::getline splits them.
class LineReader {
  public:
    explicit LineReader(string_view text) : text_(text) {}
    bool next(string_view& line) {
        if (pos_ >= text_.size()) return false;
        const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
        line = text_.substr(pos_, end - pos_);
        pos_ = end + 1;
        ++number_;
        return true;
    }
    std::size_t number() const { return number_; }
    string_view rest() const { return pos_ < text_.size() ? text_.substr(pos_) : string_view(); }

  private:
    string_view text_;
    std::size_t pos_ = 0;
    std::size_t number_ = 0;
};

// Tokens as `istream >> s` reads them, with the line each is on.
class TokenReader {
  public:
    TokenReader(string_view text, std::size_t pos, std::size_t line)
        : text_(text), pos_(pos), line_(line) {}

    std::optional<string_view> next() {
        while (pos_ < text_.size() && is_space(text_[pos_])) {
            if (text_[pos_] == '\n') ++line_;
            ++pos_;
        }
        if (pos_ == text_.size()) return std::nullopt;
        const std::size_t start = pos_;
        while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
        return text_.substr(start, pos_ - start);
    }
    bool line_has_more() const {
        for (std::size_t p = pos_; p < text_.size() && text_[p] != '\n'; ++p)
            if (!is_space(text_[p])) return true;
        return false;
    }
    // As std::getline: through the next '\n'.
    void skip_line() {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
        if (pos_ < text_.size()) {
            ++pos_;
            ++line_;
        }
    }
    std::size_t line() const { return line_; }
    std::size_t bytes_left() const { return text_.size() - pos_; }

  private:
    string_view text_;
    std::size_t pos_;
    std::size_t line_;
};

// ---- Numbers ---------------------------------------------------------------------------------

// A number as `istream >> float` reads it, except that the whole token must be numeric (istream
// stops early and misaligns every later field). nan and inf come back as such (istream fails on
// them), overflow as inf (istream fails), underflow as 0 (as istream reads it).
std::optional<float> parse_float(string_view token) {
    if (token.starts_with('+')) {
        token.remove_prefix(1);
        if (token.starts_with('-')) return std::nullopt;
    }
    if (token.empty()) return std::nullopt;
    const char* first = token.data();
    const char* last = first + token.size();
    float value = 0;
    const auto [end, ec] = std::from_chars(first, last, value);
    if (end != last) return std::nullopt;
    if (ec == std::errc::result_out_of_range) {
        double wide = 0;
        const auto r = std::from_chars(first, last, wide);
        const bool tiny = r.ec == std::errc{}
                              ? std::abs(wide) < 1.0
                              : token.find("e-") != kNone || token.find("E-") != kNone;
        const float magnitude = tiny ? 0.0f : std::numeric_limits<float>::infinity();
        return token.starts_with('-') ? -magnitude : magnitude;
    }
    if (ec != std::errc{}) return std::nullopt;
    return value;
}

bool is_finite_number(string_view token) {
    const auto v = parse_float(token);
    return v && std::isfinite(*v);
}

// An integer as `istream >> int` reads it; the whole token must be numeric.
std::optional<std::int64_t> parse_int(string_view token) {
    if (token.starts_with('+')) {
        token.remove_prefix(1);
        if (token.starts_with('-')) return std::nullopt;
    }
    std::int64_t value = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (token.empty() || ec != std::errc{} || end != token.data() + token.size())
        return std::nullopt;
    return value;
}

void check_coordinate(const Source& src, std::size_t line, string_view token) {
    const auto v = parse_float(token);
    if (!v) src.fail_at(line, fmt::format("expected a number, found '{}'", shown(token)));
    if (!std::isfinite(*v))
        src.fail_at(line, fmt::format("non-finite coordinate '{}'", shown(token)));
}

template <class T>
T load(const char* p, bool big_endian) {
    std::array<char, sizeof(T)> bytes;
    std::memcpy(bytes.data(), p, sizeof(T));
    if (big_endian != (std::endian::native == std::endian::big))
        std::reverse(bytes.begin(), bytes.end());
    return std::bit_cast<T>(bytes);
}

// ---- Faces -----------------------------------------------------------------------------------

std::string range_text(std::int64_t first, std::size_t count) {
    if (count == 0) return "the file has no vertices";
    return fmt::format("{}..{}", first, first + static_cast<std::int64_t>(count) - 1);
}

constexpr string_view kRepeatedPolygon =
    "polygon with a repeated vertex index (OpenMesh would drop or shrink it)";

// Counts a face whose indices are in range. Returns false for a polygon with a repeated index,
// which the caller refuses; a triangle with one is counted, OpenMesh drops it.
bool count_face(std::span<const std::int64_t> face, MeshScan& scan) {
    bool repeated = false;
    for (std::size_t i = 0; i < face.size() && !repeated; ++i)
        repeated = std::find(face.begin() + static_cast<std::ptrdiff_t>(i) + 1, face.end(),
                             face[i]) != face.end();
    if (repeated && face.size() > 3) return false;
    ++scan.faces;
    scan.triangles += face.size() - 2;
    if (repeated) ++scan.repeated_index_triangles;
    return true;
}

// ---- OBJ -------------------------------------------------------------------------------------

string_view strip_comment(string_view line) { return line.substr(0, line.find('#')); }

MeshScan scan_obj(const Source& src) {
    std::vector<string_view> tok;
    string_view line;

    // Pass 1, as OpenMesh's: vertices. OpenMesh skips a 'v' line it cannot parse and so shifts
    // every later index; a 'vt' line it cannot parse makes it give up.
    std::size_t vertex_total = 0;
    for (LineReader lines(src.data); lines.next(line);) {
        split(strip_comment(line), tok);
        if (tok.empty()) continue;
        if (tok[0] == "v") {
            if (tok.size() < 4) src.fail_at(lines.number(), "vertex needs 3 coordinates");
            for (int i = 1; i <= 3; ++i) check_coordinate(src, lines.number(), tok[i]);
            ++vertex_total;
        } else if (tok[0] == "vt") {
            if (tok.size() < 3 || !is_finite_number(tok[1]) || !is_finite_number(tok[2]))
                src.fail_at(lines.number(), "texture coordinate needs 2 numbers");
        }
    }

    // Pass 2: faces. Negative indices count back from the vertices so far, as in OpenMesh.
    MeshScan scan;
    std::vector<std::int64_t> face;
    std::size_t vertices_so_far = 0;
    for (LineReader lines(src.data); lines.next(line);) {
        split(strip_comment(line), tok);
        if (tok.empty()) continue;
        if (tok[0] == "v") ++vertices_so_far;
        if (tok[0] != "f") continue;
        const std::size_t n = lines.number();
        face.clear();
        for (std::size_t i = 1; i < tok.size(); ++i) {
            const string_view first = tok[i].substr(0, tok[i].find('/'));
            if (first.empty())
                src.fail_at(n, fmt::format("face corner '{}' has no vertex index", shown(tok[i])));
            const auto index = parse_int(first);
            if (!index) src.fail_at(n, fmt::format("bad face index '{}'", shown(first)));
            if (*index == 0) src.fail_at(n, "face index 0 (OBJ indices start at 1)");
            if (*index > 0) {
                if (*index > static_cast<std::int64_t>(vertex_total))
                    src.fail_at(n, fmt::format("face index {} out of range ({})", *index,
                                               range_text(1, vertex_total)));
                face.push_back(*index - 1);
            } else {
                if (-*index > static_cast<std::int64_t>(vertices_so_far))
                    src.fail_at(
                        n, fmt::format("relative face index {} out of range ({} vertices so far)",
                                       *index, vertices_so_far));
                face.push_back(static_cast<std::int64_t>(vertices_so_far) + *index);
            }
        }
        if (face.size() < 3)
            src.fail_at(n, fmt::format("face with {} vertices (at least 3 needed)", face.size()));
        if (!count_face(face, scan)) src.fail_at(n, kRepeatedPolygon);
    }
    return scan;
}

// ---- OFF -------------------------------------------------------------------------------------

// Checks that `tokens` numbers of at least one character each can fit in `room` bytes, so absurd
// declared counts are refused before OpenMesh reserves memory for them. (Faces count as their
// vertex count alone, so that a short face gets its own message.)
void check_fits(const Source& src, std::size_t line, std::uint64_t tokens, std::uint64_t room,
                string_view what) {
    if (tokens > 0 && 2 * tokens - 1 > room)
        src.fail_at(
            line,
            fmt::format("declares {}, which cannot fit in the remaining {} bytes (truncated?)",
                        what, room));
}

MeshScan scan_off_binary(const Source& src, std::size_t pos) {
    const string_view text = src.data;
    if (text.size() - pos < 12) src.fail("file ends before the counts (truncated?)");
    const std::uint64_t nv = load<std::uint32_t>(text.data() + pos, false);
    const std::uint64_t nf = load<std::uint32_t>(text.data() + pos + 4, false);
    pos += 12;
    if (12 * nv + 4 * nf > text.size() - pos)
        src.fail(fmt::format(
            "declares {} vertices and {} faces, which cannot fit in the remaining {} bytes "
            "(truncated?)",
            nv, nf, text.size() - pos));
    for (std::uint64_t i = 0; i < nv; ++i, pos += 12)
        for (int c = 0; c < 3; ++c) {
            const float v = load<float>(text.data() + pos + 4 * c, false);
            if (!std::isfinite(v))
                src.fail(fmt::format("vertex {}: non-finite coordinate {}", i, v));
        }
    MeshScan scan;
    std::vector<std::int64_t> face;
    for (std::uint64_t i = 0; i < nf; ++i) {
        const auto need = [&](std::uint64_t bytes) {
            if (text.size() - pos < bytes)
                src.fail(fmt::format("file ends after {} of {} faces (truncated?)", i, nf));
        };
        need(4);
        const std::uint32_t k = load<std::uint32_t>(text.data() + pos, false);
        pos += 4;
        if (k < 3) src.fail(fmt::format("face {}: {} vertices (at least 3 needed)", i, k));
        need(4ull * k);
        face.clear();
        for (std::uint32_t j = 0; j < k; ++j, pos += 4) {
            const std::uint32_t index = load<std::uint32_t>(text.data() + pos, false);
            if (index >= nv)
                src.fail(fmt::format("face {}: index {} out of range ({})", i, index,
                                     range_text(0, nv)));
            face.push_back(index);
        }
        if (!count_face(face, scan)) src.fail(fmt::format("face {}: {}", i, kRepeatedPolygon));
    }
    if (pos != text.size())
        src.fail(fmt::format("{} bytes of unexpected data after the last face", text.size() - pos));
    return scan;
}

MeshScan scan_off(const Source& src) {
    const string_view text = src.data;
    // OpenMesh takes the first line as the header and reads the counts after it.
    const std::size_t header_end = std::min(text.find('\n'), text.size());
    string_view header = trim(text.substr(0, header_end));
    const bool texcoords = header.starts_with("ST");
    if (texcoords) header.remove_prefix(2);
    const bool colors = header.starts_with('C');
    if (colors) header.remove_prefix(1);
    const bool normals = header.starts_with('N');
    if (normals) header.remove_prefix(1);
    if (header == "OFF BINARY") {
        if (texcoords || colors || normals)
            src.fail_at(1, "binary OFF with ST, C or N is not supported");
        // A file that ends with the header line has no '\n' to skip (found by fuzz_off: the
        // position past the end made the size check underflow and read out of bounds).
        return scan_off_binary(src, std::min(header_end + 1, text.size()));
    }
    if (header != "OFF")
        src.fail_at(1,
                    "not an OFF file: the first line must be [ST][C][N]OFF, with the counts on the "
                    "next line");

    TokenReader in(text, std::min(header_end + 1, text.size()), 2);
    const auto next = [&]() {
        const auto t = in.next();
        if (t && t->starts_with('#'))
            src.fail_at(in.line(),
                        "comments are not supported (OpenMesh's OFF reader takes them for data)");
        return t;
    };
    const auto count = [&](string_view what) -> std::uint64_t {
        const auto t = next();
        if (!t) src.fail_at(in.line(), "file ends before the counts (truncated?)");
        const auto v = parse_int(*t);
        if (!v || *v < 0 || *v > kMaxU32)
            src.fail_at(in.line(), fmt::format("bad {} count '{}'", what, shown(*t)));
        return static_cast<std::uint64_t>(*v);
    };
    const std::uint64_t nv = count("vertex");
    const std::size_t counts_line = in.line();
    const std::uint64_t nf = count("face");
    count("edge");
    // A missing edge count would make OpenMesh take the first coordinate for it.
    if (in.line() != counts_line)
        src.fail_at(counts_line, "the counts line needs 3 numbers: vertices faces edges");
    check_fits(src, counts_line, nv * (normals ? 6 : 3) + nf, in.bytes_left(),
               fmt::format("{} vertices and {} faces", nv, nf));

    for (std::uint64_t i = 0; i < nv; ++i) {
        for (int c = 0; c < (normals ? 6 : 3); ++c) {
            const auto t = next();
            if (!t)
                src.fail_at(in.line(),
                            fmt::format("file ends after {} of {} vertices (truncated?)", i, nv));
            check_coordinate(src, in.line(), *t);
        }
        // OpenMesh reads the rest of a vertex line as colour and texture coordinates.
        if (!colors && !texcoords && in.line_has_more())
            src.fail_at(
                in.line(),
                "unexpected values after the vertex coordinates (colours need a COFF header)");
        in.skip_line();
    }

    MeshScan scan;
    std::vector<std::int64_t> face;
    for (std::uint64_t i = 0; i < nf; ++i) {
        const auto truncated = [&] {
            src.fail_at(in.line(),
                        fmt::format("file ends after {} of {} faces (truncated?)", i, nf));
        };
        const auto t = next();
        if (!t) truncated();
        const std::size_t line = in.line();
        const auto k = parse_int(*t);
        if (!k || *k < 0) src.fail_at(line, fmt::format("bad face vertex count '{}'", shown(*t)));
        if (*k < 3) src.fail_at(line, fmt::format("face with {} vertices (at least 3 needed)", *k));
        face.clear();
        for (std::int64_t j = 0; j < *k; ++j) {
            const auto it = next();
            if (!it) truncated();
            const auto index = parse_int(*it);
            if (!index) src.fail_at(in.line(), fmt::format("bad face index '{}'", shown(*it)));
            if (*index < 0 || static_cast<std::uint64_t>(*index) >= nv)
                src.fail_at(in.line(), fmt::format("face index {} out of range ({})", *index,
                                                   range_text(0, nv)));
            face.push_back(*index);
        }
        if (!count_face(face, scan)) src.fail_at(line, kRepeatedPolygon);
        // OpenMesh reads the rest of a face line as its colour only with a C header.
        if (colors)
            in.skip_line();
        else if (in.line_has_more())
            src.fail_at(
                in.line(),
                "unexpected values after the face indices (face colours need a COFF header)");
    }
    if (next())
        src.fail_at(in.line(), "unexpected data after the last face (more faces than declared?)");
    return scan;
}

// ---- PLY -------------------------------------------------------------------------------------

enum class Scalar { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

std::optional<Scalar> scalar_from_name(string_view name) {
    static constexpr std::pair<string_view, Scalar> kNames[] = {
        {"char", Scalar::int8},      {"int8", Scalar::int8},       {"uchar", Scalar::uint8},
        {"uint8", Scalar::uint8},    {"short", Scalar::int16},     {"int16", Scalar::int16},
        {"ushort", Scalar::uint16},  {"uint16", Scalar::uint16},   {"int", Scalar::int32},
        {"int32", Scalar::int32},    {"uint", Scalar::uint32},     {"uint32", Scalar::uint32},
        {"float", Scalar::float32},  {"float32", Scalar::float32}, {"double", Scalar::float64},
        {"float64", Scalar::float64}};
    for (const auto& [n, s] : kNames)
        if (n == name) return s;
    return std::nullopt;
}

std::size_t scalar_size(Scalar s) {
    switch (s) {
        case Scalar::int8:
        case Scalar::uint8:
            return 1;
        case Scalar::int16:
        case Scalar::uint16:
            return 2;
        case Scalar::int32:
        case Scalar::uint32:
        case Scalar::float32:
            return 4;
        case Scalar::float64:
            return 8;
    }
    return 0;
}

bool is_float(Scalar s) { return s == Scalar::float32 || s == Scalar::float64; }

double read_scalar(const char* p, Scalar s, bool big_endian) {
    switch (s) {
        case Scalar::int8:
            return load<std::int8_t>(p, big_endian);
        case Scalar::uint8:
            return load<std::uint8_t>(p, big_endian);
        case Scalar::int16:
            return load<std::int16_t>(p, big_endian);
        case Scalar::uint16:
            return load<std::uint16_t>(p, big_endian);
        case Scalar::int32:
            return load<std::int32_t>(p, big_endian);
        case Scalar::uint32:
            return load<std::uint32_t>(p, big_endian);
        case Scalar::float32:
            return load<float>(p, big_endian);
        case Scalar::float64:
            return load<double>(p, big_endian);
    }
    return 0;
}

// How OpenMesh reads a property, which decides what the scan must check.
enum class Role {
    other,       // skipped (ascii: one token of any kind)
    coordinate,  // vertex x, y, z: read as float
    number,      // normals, texture coordinates: read as float
    color,       // read as float for float32, else as an integer
    indices,     // the face's vertex index list
};

struct PlyProperty {
    std::string name;
    Scalar type{};           // value type; entry type of a list
    std::string count_name;  // list count type as written; empty for a scalar
    Scalar count{};          // list count type
    Role role = Role::other;
    std::size_t line = 0;
};

struct PlyElement {
    std::string name;
    std::uint64_t count = 0;
    std::vector<PlyProperty> properties;
    std::size_t line = 0;
};

enum class PlyEncoding { ascii, little_endian, big_endian };

struct PlyHeader {
    PlyEncoding encoding{};
    std::vector<PlyElement> elements;
    std::size_t ascii_start = 0;   // just after the end_header token
    std::size_t binary_start = 0;  // after the end_header line
    std::size_t end_line = 0;      // line of end_header
};

bool is_header_keyword(string_view t) {
    return t == "format" || t == "comment" || t == "element" || t == "property" ||
           t == "end_header" || t == "obj_info";
}

PlyHeader parse_ply_header(const Source& src) {
    const string_view text = src.data;
    const auto offset_after = [&](string_view token) {
        return static_cast<std::size_t>(token.data() + token.size() - text.data());
    };
    PlyHeader header;
    std::vector<string_view> tok;
    string_view line;
    LineReader lines(text);
    // Where OpenMesh's header tokenizer stands before it reads end_header: it finds the binary
    // data from there by assuming "\nend_header\n" (or CRLF) follows.
    std::size_t om_pos = 0;
    while (true) {
        if (!lines.next(line)) {
            if (lines.number() <= 1) src.fail("not a PLY file: the first line must be 'ply'");
            src.fail("the header has no end_header line (truncated?)");
        }
        const std::size_t n = lines.number();
        split(line, tok);
        if (n == 1) {
            if (trim(line) != "ply" && trim(line) != "PLY")
                src.fail_at(1, "not a PLY file: the first line must be 'ply'");
            continue;
        }
        if (n == 2) {
            if (tok.size() != 3 || tok[0] != "format")
                src.fail_at(2,
                            "expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
            if (tok[1] == "ascii")
                header.encoding = PlyEncoding::ascii;
            else if (tok[1] == "binary_little_endian")
                header.encoding = PlyEncoding::little_endian;
            else if (tok[1] == "binary_big_endian")
                header.encoding = PlyEncoding::big_endian;
            else
                src.fail_at(2, fmt::format("unknown PLY format '{}'", shown(tok[1])));
            // OpenMesh loops forever on a version it cannot read as a number (found by fuzz_ply).
            if (const auto version = parse_float(tok[2]); !version || *version != 1.0f)
                src.fail_at(2, fmt::format("PLY version '{}' is not supported (only 1.0)",
                                           shown(tok[2])));
            om_pos = offset_after(tok.back());
            continue;
        }
        if (tok.empty()) continue;  // whitespace to OpenMesh's tokenizer
        const string_view keyword = tok[0];
        if (keyword == "comment") {
            om_pos = offset_after(line) + 1;  // OpenMesh getline()s it
            continue;
        }
        if (keyword == "end_header") {
            if (tok.size() != 1) src.fail_at(n, "unexpected text after end_header");
            header.ascii_start = offset_after(tok[0]);
            header.binary_start = std::min(offset_after(line) + 1, text.size());
            header.end_line = n;
            if (header.encoding != PlyEncoding::ascii) {
                const bool crlf = text.substr(om_pos, 2) == "\r\n";
                if (om_pos + (crlf ? 14 : 12) != header.binary_start ||
                    !(line == "end_header" || line == "end_header\r"))
                    src.fail_at(n,
                                "OpenMesh misplaces the binary data after this header (a comment, "
                                "blank line or trailing space just before or after end_header)");
            }
            return header;
        }
        om_pos = offset_after(tok.back());
        if (keyword == "obj_info") {
            // OpenMesh reads obj_info text word by word as header keywords.
            for (std::size_t i = 1; i < tok.size(); ++i)
                if (is_header_keyword(tok[i]))
                    src.fail_at(
                        n,
                        fmt::format("OpenMesh reads the word '{}' in obj_info as a header keyword",
                                    tok[i]));
        } else if (keyword == "element") {
            const auto count = tok.size() == 3 ? parse_int(tok[2]) : std::nullopt;
            if (!count || *count < 0 || *count > kMaxU32)
                src.fail_at(n, "expected 'element NAME COUNT'");
            header.elements.push_back(
                {std::string(tok[1]), static_cast<std::uint64_t>(*count), {}, n});
        } else if (keyword == "property") {
            if (header.elements.empty()) src.fail_at(n, "property before any element");
            PlyProperty p;
            p.line = n;
            const bool list = tok.size() > 1 && tok[1] == "list";
            if (list ? tok.size() != 5 : tok.size() != 3)
                src.fail_at(
                    n, "expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'");
            const string_view type_name = list ? tok[3] : tok[1];
            const auto type = scalar_from_name(type_name);
            if (!type) src.fail_at(n, fmt::format("unknown property type '{}'", shown(type_name)));
            p.type = *type;
            p.name = std::string(tok.back());
            if (list) {
                // OpenMesh refuses the file for other count types, even in elements it skips.
                const string_view ct = tok[2];
                if (ct != "uchar" && ct != "uint8" && ct != "uint16" && ct != "int")
                    src.fail_at(
                        n,
                        fmt::format("list count type '{}' is not supported (OpenMesh reads uchar, "
                                    "uint8, uint16 and int)",
                                    shown(ct)));
                p.count_name = std::string(ct);
                p.count = *scalar_from_name(ct);
            }
            header.elements.back().properties.push_back(std::move(p));
        } else {
            src.fail_at(n, fmt::format("unknown header keyword '{}'", shown(keyword)));
        }
    }
}

// Gives each property the role OpenMesh reads it in and refuses what it would misread.
// Returns the index of the face element (elements.size() if none); OpenMesh stops there.
std::size_t check_ply_elements(const Source& src, std::vector<PlyElement>& elements) {
    const auto face_it = std::find_if(elements.begin(), elements.end(),
                                      [](const PlyElement& el) { return el.name == "face"; });
    const auto face_at = static_cast<std::size_t>(face_it - elements.begin());
    // OpenMesh's ascii reader takes the face count from the last face element.
    if (face_it != elements.end() &&
        std::any_of(face_it + 1, elements.end(),
                    [](const PlyElement& el) { return el.name == "face"; }))
        src.fail_at(face_it->line, "a second 'face' element");
    std::size_t vertex_at = elements.size();
    for (std::size_t e = 0; e < elements.size() && e <= face_at; ++e) {
        PlyElement& el = elements[e];
        const bool vertex = el.name == "vertex";
        const bool face = el.name == "face";
        if (vertex) {
            if (vertex_at != elements.size()) src.fail_at(el.line, "a second 'vertex' element");
            vertex_at = e;
        }
        int xyz[3] = {0, 0, 0};
        int index_lists = 0;
        for (PlyProperty& p : el.properties) {
            const string_view name = p.name;
            if (face && index_lists == 0 && p.count_name.empty())
                src.fail_at(
                    p.line,
                    fmt::format(
                        "face property '{}' before vertex_indices is not supported (OpenMesh "
                        "discards it and misreads every face)",
                        shown(name)));
            if (!p.count_name.empty()) {
                if (!face || (name != "vertex_indices" && name != "vertex_index"))
                    src.fail_at(
                        p.line,
                        fmt::format("list property '{}' of element '{}' is not supported (OpenMesh "
                                    "misreads it)",
                                    shown(name), shown(el.name)));
                if (is_float(p.type))
                    src.fail_at(p.line, "vertex indices must have an integer type");
                p.role = Role::indices;
                ++index_lists;
                continue;
            }
            const bool color =
                name == "red" || name == "green" || name == "blue" || name == "alpha" ||
                (vertex &&
                 (name == "diffuse_red" || name == "diffuse_green" || name == "diffuse_blue"));
            if (vertex && (name == "x" || name == "y" || name == "z")) {
                p.role = Role::coordinate;
                ++xyz[name[0] - 'x'];
            } else if (vertex && (name == "nx" || name == "ny" || name == "nz" || name == "u" ||
                                  name == "v" || name == "s" || name == "t")) {
                p.role = Role::number;
            } else if ((vertex || face) && color) {
                p.role = Role::color;
                if (p.type == Scalar::float64)
                    src.fail_at(
                        p.line,
                        fmt::format("double colour '{}' is not supported (OpenMesh misreads it)",
                                    name));
            }
            if ((p.role == Role::coordinate || p.role == Role::number) && !is_float(p.type))
                src.fail_at(
                    p.line,
                    fmt::format(
                        "vertex property '{}' must be float or double (OpenMesh reads it so)",
                        shown(name)));
        }
        if (vertex && (xyz[0] != 1 || xyz[1] != 1 || xyz[2] != 1))
            src.fail_at(el.line, "the vertex element needs exactly one each of x, y and z");
        if (face && index_lists != 1)
            src.fail_at(el.line, "the face element needs exactly one vertex_indices list");
    }
    if (face_at < elements.size() && vertex_at > face_at)
        src.fail_at(elements[face_at].line, "the face element needs a vertex element before it");
    return face_at;
}

std::uint64_t vertex_count(const std::vector<PlyElement>& elements) {
    for (const PlyElement& el : elements)
        if (el.name == "vertex") return el.count;
    return 0;
}

MeshScan scan_ply_binary(const Source& src, const PlyHeader& header, std::size_t face_at) {
    const string_view text = src.data;
    const bool big = header.encoding == PlyEncoding::big_endian;
    const std::uint64_t nv = vertex_count(header.elements);
    std::size_t pos = header.binary_start;
    MeshScan scan;
    std::vector<std::int64_t> face;
    for (std::size_t e = 0; e <= face_at && e < header.elements.size(); ++e) {
        const PlyElement& el = header.elements[e];
        std::uint64_t min_row = 0;
        for (const PlyProperty& p : el.properties)
            min_row += scalar_size(p.role == Role::indices ? p.count : p.type);
        if (min_row * el.count > text.size() - pos)
            src.fail(
                fmt::format("declares {} '{}' elements, which cannot fit in the remaining {} bytes "
                            "(truncated?)",
                            el.count, shown(el.name), text.size() - pos));
        for (std::uint64_t i = 0; i < el.count; ++i) {
            const auto need = [&](std::uint64_t bytes) {
                if (text.size() - pos < bytes)
                    src.fail(fmt::format("file ends inside {} {} of {} (truncated?)",
                                         shown(el.name), i, el.count));
            };
            for (const PlyProperty& p : el.properties) {
                if (p.role != Role::indices) {
                    need(scalar_size(p.type));
                    if (p.role == Role::coordinate) {
                        const auto v =
                            static_cast<float>(read_scalar(text.data() + pos, p.type, big));
                        if (!std::isfinite(v))
                            src.fail(fmt::format("vertex {}: non-finite coordinate {} = {}", i,
                                                 p.name, v));
                    }
                    pos += scalar_size(p.type);
                    continue;
                }
                need(scalar_size(p.count));
                const double k = read_scalar(text.data() + pos, p.count, big);
                pos += scalar_size(p.count);
                if (k < 3) src.fail(fmt::format("face {}: {} vertices (at least 3 needed)", i, k));
                const auto kk = static_cast<std::uint64_t>(k);
                need(kk * scalar_size(p.type));
                face.clear();
                for (std::uint64_t j = 0; j < kk; ++j, pos += scalar_size(p.type)) {
                    const double index = read_scalar(text.data() + pos, p.type, big);
                    if (index < 0 || index >= static_cast<double>(nv))
                        src.fail(fmt::format("face {}: index {} out of range ({})", i, index,
                                             range_text(0, nv)));
                    face.push_back(static_cast<std::int64_t>(index));
                }
                if (!count_face(face, scan))
                    src.fail(fmt::format("face {}: {}", i, kRepeatedPolygon));
            }
        }
    }
    if (face_at + 1 == header.elements.size() && trim(text.substr(pos)) != "")
        src.fail(fmt::format("{} bytes of unexpected data after the last face", text.size() - pos));
    return scan;
}

MeshScan scan_ply_ascii(const Source& src, const PlyHeader& header, std::size_t face_at) {
    const std::uint64_t nv = vertex_count(header.elements);
    TokenReader in(src.data, header.ascii_start, header.end_line);
    MeshScan scan;
    std::vector<std::int64_t> face;
    for (std::size_t e = 0; e <= face_at && e < header.elements.size(); ++e) {
        const PlyElement& el = header.elements[e];
        check_fits(src, header.end_line, el.count * el.properties.size(), in.bytes_left(),
                   fmt::format("{} '{}' elements", el.count, shown(el.name)));
        for (std::uint64_t i = 0; i < el.count; ++i) {
            const auto next = [&] {
                const auto t = in.next();
                if (!t)
                    src.fail_at(in.line(), fmt::format("file ends inside {} {} of {} (truncated?)",
                                                       shown(el.name), i, el.count));
                return *t;
            };
            for (const PlyProperty& p : el.properties) {
                switch (p.role) {
                    case Role::other:
                        next();
                        break;
                    case Role::coordinate:
                        check_coordinate(src, in.line(), next());
                        break;
                    case Role::number:
                    case Role::color: {
                        const string_view t = next();
                        const auto integer = parse_int(t);
                        const bool ok =
                            p.role == Role::number || is_float(p.type)
                                ? is_finite_number(t)
                                : integer && *integer >= std::numeric_limits<std::int32_t>::min() &&
                                      *integer <= std::numeric_limits<std::int32_t>::max();
                        if (!ok)
                            src.fail_at(in.line(),
                                        fmt::format("bad value '{}' for '{}'", shown(t), p.name));
                        break;
                    }
                    case Role::indices: {
                        const string_view t = next();
                        const std::size_t line = in.line();
                        const auto k = parse_int(t);
                        if (!k || *k < 0)
                            src.fail_at(line, fmt::format("bad face vertex count '{}'", shown(t)));
                        if (*k < 3)
                            src.fail_at(
                                line, fmt::format("face with {} vertices (at least 3 needed)", *k));
                        face.clear();
                        for (std::int64_t j = 0; j < *k; ++j) {
                            const string_view it = next();
                            const auto index = parse_int(it);
                            if (!index)
                                src.fail_at(in.line(),
                                            fmt::format("bad face index '{}'", shown(it)));
                            if (*index < 0 || static_cast<std::uint64_t>(*index) >= nv)
                                src.fail_at(in.line(),
                                            fmt::format("face index {} out of range ({})", *index,
                                                        range_text(0, nv)));
                            face.push_back(*index);
                        }
                        if (!count_face(face, scan)) src.fail_at(line, kRepeatedPolygon);
                        break;
                    }
                }
            }
        }
    }
    if (face_at + 1 == header.elements.size() && in.next())
        src.fail_at(in.line(), "unexpected data after the last face (more faces than declared?)");
    return scan;
}

MeshScan scan_ply(const Source& src) {
    PlyHeader header = parse_ply_header(src);
    const std::size_t face_at = check_ply_elements(src, header.elements);
    return header.encoding == PlyEncoding::ascii ? scan_ply_ascii(src, header, face_at)
                                                 : scan_ply_binary(src, header, face_at);
}

// ---- STL -------------------------------------------------------------------------------------

// OpenMesh's STL reader merges vertices whose coordinates all differ by at most FLT_MIN.
bool stl_merges(const std::array<float, 3>& a, const std::array<float, 3>& b) {
    for (int c = 0; c < 3; ++c)
        if (!(std::fabs(a[c] - b[c]) <= std::numeric_limits<float>::min())) return false;
    return true;
}

void count_stl_facet(const std::array<std::array<float, 3>, 3>& v, MeshScan& scan) {
    ++scan.faces;
    ++scan.triangles;
    if (stl_merges(v[0], v[1]) || stl_merges(v[0], v[2]) || stl_merges(v[1], v[2]))
        ++scan.repeated_index_triangles;
}

MeshScan scan_stl_binary(const Source& src, std::uint64_t n) {
    MeshScan scan;
    for (std::uint64_t i = 0; i < n; ++i) {
        const char* p = src.data.data() + 84 + 50 * i + 12;  // after the facet normal
        std::array<std::array<float, 3>, 3> v;
        for (int k = 0; k < 3; ++k)
            for (int c = 0; c < 3; ++c) {
                v[k][c] = load<float>(p + 12 * k + 4 * c, false);
                if (!std::isfinite(v[k][c]))
                    src.fail(
                        fmt::format("triangle {}: non-finite vertex coordinate {}", i, v[k][c]));
            }
        count_stl_facet(v, scan);
    }
    return scan;
}

MeshScan scan_stl_ascii(const Source& src) {
    enum class State { outside, solid, facet, loop, endloop } state = State::outside;
    MeshScan scan;
    std::vector<string_view> tok;
    string_view line;
    LineReader lines(src.data);
    while (lines.next(line)) {
        const std::size_t n = lines.number();
        split(line, tok);
        if (tok.empty()) continue;
        const std::string keyword = lower(tok[0]);
        // OpenMesh starts a facet at any line that contains "outer" or "OUTER".
        const bool om_outer = line.find("outer") != kNone || line.find("OUTER") != kNone;
        if (state == State::facet && keyword == "outer") {
            if (tok.size() != 2 || lower(tok[1]) != "loop") src.fail_at(n, "expected 'outer loop'");
            if (!om_outer)
                src.fail_at(n, "OpenMesh only recognises 'outer loop' in lower or upper case");
            std::array<std::array<float, 3>, 3> v;
            for (auto& vertex : v) {  // OpenMesh reads exactly the next three lines
                if (!lines.next(line)) src.fail_at(n, "file ends inside a facet (truncated?)");
                split(line, tok);
                if (tok.empty() && trim(lines.rest()).empty())
                    src.fail_at(lines.number(), "file ends inside a facet (truncated?)");
                if (tok.size() != 4 || lower(tok[0]) != "vertex")
                    src.fail_at(lines.number(),
                                "expected 'vertex X Y Z' (a facet has exactly 3 vertices)");
                for (int c = 0; c < 3; ++c) {
                    check_coordinate(src, lines.number(), tok[c + 1]);
                    vertex[c] = *parse_float(tok[c + 1]);
                }
            }
            count_stl_facet(v, scan);
            state = State::loop;
            continue;
        }
        if (om_outer)
            src.fail_at(n, "OpenMesh takes any line containing 'outer' for the start of a facet");
        const auto expect = [&](string_view word, State next) {
            if (keyword != word)
                src.fail_at(n, fmt::format("expected '{}', found '{}'", word, shown(tok[0])));
            state = next;
        };
        switch (state) {
            case State::outside:
                expect("solid", State::solid);
                break;
            case State::solid:
                if (keyword == "endsolid")
                    state = State::outside;
                else
                    expect("facet", State::facet);
                break;
            case State::facet:
                expect("outer", State::loop);
                break;
            case State::loop:
                expect("endloop", State::endloop);
                break;
            case State::endloop:
                expect("endfacet", State::solid);
                break;
        }
    }
    if (state != State::outside)
        src.fail_at(lines.number(), "file ends before 'endsolid' (truncated?)");
    return scan;
}

MeshScan scan_stl(const Source& src) {
    const string_view text = src.data;
    // OpenMesh reads binary exactly when the size matches the header's triangle count.
    const std::uint64_t n = text.size() >= 84 ? load<std::uint32_t>(text.data() + 80, false) : 0;
    const std::uint64_t binary_size = 84 + 50 * n;
    if (text.size() >= 84 && binary_size == text.size()) return scan_stl_binary(src, n);
    const bool text_like = text.find('\0') == kNone;
    if (text_like && lower(trim(text.substr(0, 80))).starts_with("solid"))
        return scan_stl_ascii(src);
    if (text.size() >= 84 && !text_like)
        src.fail(fmt::format(
            "truncated or padded binary STL: the header declares {} triangles ({} bytes) but the "
            "file has {} bytes",
            n, binary_size, text.size()));
    src.fail(
        "not an STL file: ASCII STL starts with 'solid', binary STL is 84 bytes plus 50 per "
        "triangle");
}

}  // namespace

std::optional<MeshFormat> mesh_format_from_extension(const std::filesystem::path& path) {
    const std::string ext = lower(path.extension().string());
    if (ext == ".obj") return MeshFormat::obj;
    if (ext == ".off") return MeshFormat::off;
    if (ext == ".ply") return MeshFormat::ply;
    if (ext == ".stl") return MeshFormat::stl;
    return std::nullopt;
}

MeshScan scan_mesh_data(std::string_view data, const std::string& name, MeshFormat format) {
    const Source src{name, data};
    if (data.empty()) src.fail("empty file");
    switch (format) {
        case MeshFormat::obj:
            return scan_obj(src);
        case MeshFormat::off:
            return scan_off(src);
        case MeshFormat::ply:
            return scan_ply(src);
        case MeshFormat::stl:
            return scan_stl(src);
    }
    src.fail("unknown mesh format");
}

MeshScan scan_mesh(const std::filesystem::path& path, MeshFormat format) {
    const std::string data = read_whole_file(path);
    return scan_mesh_data(data, path.string(), format);
}

}  // namespace gridshadow
