#include "static_files.hpp"

#include <array>
#include <cstdio>
#include <system_error>
#include <utility>

namespace server {
namespace {

int hex_value(char c) {
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    if (c >= 'A' && c <= 'F')
        return c - 'A' + 10;
    return -1;
}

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

std::optional<std::string> percent_decode(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (std::size_t i = 0; i < text.size(); ++i) {
        char c = text[i];
        if (c == '%') {
            if (i + 2 >= text.size())
                return std::nullopt;
            const int hi = hex_value(text[i + 1]);
            const int lo = hex_value(text[i + 2]);
            if (hi < 0 || lo < 0)
                return std::nullopt;
            c = static_cast<char>(hi * 16 + lo);
            i += 2;
        }
        if (c == '\0')
            return std::nullopt;
        out.push_back(c);
    }
    return out;
}

std::optional<std::filesystem::path> resolve_static_file(const std::filesystem::path& web_root,
                                                         std::string_view target) {
    const auto query = target.find_first_of("?#");
    if (query != std::string_view::npos)
        target = target.substr(0, query);
    if (target.empty() || target.front() != '/')
        return std::nullopt;
    const auto decoded = percent_decode(target);
    if (!decoded || decoded->find("..") != std::string::npos ||
        decoded->find('\\') != std::string::npos) {
        return std::nullopt;
    }
    std::error_code ec;
    const auto root = std::filesystem::canonical(web_root, ec);
    if (ec)
        return std::nullopt;
    std::filesystem::path file = root / std::filesystem::path(decoded->substr(1));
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
