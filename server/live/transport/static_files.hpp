#pragma once
// Mapping request targets to files under the web root, safely (no Beast here: unit-testable).
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace server {

// The file that `target` (the request target, query allowed) names under `web_root`, or nullopt
// when the target does not parse (see RequestTarget), or its path is outside the root after
// decoding and resolving symlinks, is not a regular file, or contains `..` or a backslash. "/" and
// directories map to their index.html.
std::optional<std::filesystem::path> resolve_static_file(const std::filesystem::path& web_root,
                                                         std::string_view target);

// A validator for conditional requests, from the file's size and modification time, quoted as an
// ETag header wants it; "" when the file cannot be read.
std::string entity_tag(const std::filesystem::path& file);

// The Content-Type for a file name, by extension; application/octet-stream when unknown.
std::string_view content_type_for(const std::filesystem::path& file);

}  // namespace server
