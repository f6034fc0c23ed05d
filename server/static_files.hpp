#pragma once
// Mapping request targets to files under the web root, safely (no Beast here: unit-testable).
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace server {

// Percent-decodes a URL path. Returns nullopt for malformed escapes and for a decoded NUL.
std::optional<std::string> percent_decode(std::string_view text);

// The file that `target` (the request target, query allowed) names under `web_root`, or nullopt
// when it is outside the root after decoding and resolving symlinks, is not a regular file, or
// contains `..`, a backslash or a NUL. "/" and directories map to their index.html.
std::optional<std::filesystem::path> resolve_static_file(const std::filesystem::path& web_root,
                                                         std::string_view target);

// A validator for conditional requests, from the file's size and modification time, quoted as an
// ETag header wants it; "" when the file cannot be read.
std::string entity_tag(const std::filesystem::path& file);

// The Content-Type for a file name, by extension; application/octet-stream when unknown.
std::string_view content_type_for(const std::filesystem::path& file);

}  // namespace server
