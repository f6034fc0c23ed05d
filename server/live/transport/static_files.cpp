#include "live/transport/static_files.hpp"

#include <array>
#include <cstdio>
#include <system_error>
#include <utility>

#include "live/transport/request_target.hpp"

namespace server {
namespace {

bool is_inside(const std::filesystem::path& root, const std::filesystem::path& candidate) {
    auto r = root.begin();
    auto c = candidate.begin();
    for (; r != root.end(); ++r, ++c) {
        if (c == candidate.end() || *r != *c)
            return false;
    }
    return true;
}

}  // namespace

std::optional<std::filesystem::path> resolve_static_file(const std::filesystem::path& web_root,
                                                         std::string_view target) {
    const auto parsed = RequestTarget::parse(target);
    if (!parsed)
        return std::nullopt;
    const std::string& decoded = parsed->path();
    if (decoded.find("..") != std::string::npos || decoded.find('\\') != std::string::npos)
        return std::nullopt;
    std::error_code ec;
    const auto root = std::filesystem::canonical(web_root, ec);
    if (ec)
        return std::nullopt;
    std::filesystem::path file = root / std::filesystem::path(decoded.substr(1));
    if (std::filesystem::is_directory(file, ec))
        file /= "index.html";
    const auto resolved = std::filesystem::canonical(file, ec);
    if (ec || !is_inside(root, resolved) || !std::filesystem::is_regular_file(resolved, ec)) {
        return std::nullopt;
    }
    return resolved;
}

std::string_view content_type_for(const std::filesystem::path& file) {
    static constexpr std::array<std::pair<std::string_view, std::string_view>, 12> kTypes = {{
        {".html", "text/html; charset=utf-8"},
        {".js", "text/javascript; charset=utf-8"},
        {".mjs", "text/javascript; charset=utf-8"},
        {".css", "text/css; charset=utf-8"},
        {".json", "application/json"},
        {".svg", "image/svg+xml"},
        {".png", "image/png"},
        {".ico", "image/x-icon"},
        {".txt", "text/plain; charset=utf-8"},
        {".csv", "text/csv; charset=utf-8"},
        {".map", "application/json"},
        {".wasm", "application/wasm"},
    }};
    const std::string ext = file.extension().string();
    for (const auto& [suffix, type] : kTypes) {
        if (ext == suffix)
            return type;
    }
    return "application/octet-stream";
}

std::string entity_tag(const std::filesystem::path& file) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(file, ec);
    if (ec)
        return "";
    const auto modified = std::filesystem::last_write_time(file, ec);
    if (ec)
        return "";
    const auto ticks = modified.time_since_epoch().count();
    char text[64];
    std::snprintf(text, sizeof text, "\"%llx-%llx\"", static_cast<unsigned long long>(size),
                  static_cast<unsigned long long>(ticks));
    return text;
}

}  // namespace server
