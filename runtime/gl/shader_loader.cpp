#include "shader_loader.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "atomic_file.hpp"

namespace gridshadow {
namespace {

// Far above any shader; only there so a wrong path (a mesh, a device) fails fast.
constexpr std::size_t max_shader_bytes = 16u << 20;

}  // namespace

std::string load_shader_text(EmbeddedLookup embedded, std::string_view name,
                             const std::optional<std::filesystem::path>& dir) {
    if (dir) {
        const std::vector<std::byte> bytes = read_file_bytes(*dir / name, max_shader_bytes);
        return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
    }
    const std::optional<std::string_view> text =
        embedded != nullptr ? embedded(name) : std::nullopt;
    if (!text) throw std::runtime_error(fmt::format("{}: no embedded shader of that name", name));
    return std::string(*text);
}

std::vector<ShaderSource> load_shader_sources(EmbeddedLookup embedded,
                                              const std::vector<std::string>& names,
                                              const std::optional<std::filesystem::path>& dir) {
    std::vector<ShaderSource> sources;
    sources.reserve(names.size());
    for (const std::string& name : names)
        sources.push_back({name, load_shader_text(embedded, name, dir)});
    return sources;
}

}  // namespace gridshadow
