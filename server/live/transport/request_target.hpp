#pragma once
// The target of an HTTP request ("/api/sessions/3?every=30"), parsed by Boost.URL as the
// origin-form of RFC 9112 section 3.2.1. Boost.URL stays in request_target.cpp.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace server {

class RequestTarget {
public:
    // nullopt when `target` is not an origin-form target: no leading '/', a malformed
    // percent-escape, a character a URL may not hold, or a path that decodes to a NUL.
    static std::optional<RequestTarget> parse(std::string_view target);

    // The path, percent-decoded ("/a%20b" is "/a b"); the query is not part of it.
    const std::string& path() const { return path_; }

    // The decoded value of the first `key=` in the query; nullopt when there is none.
    std::optional<std::string> query_value(std::string_view key) const;

private:
    RequestTarget(std::string path, std::string query)
        : path_(std::move(path)), query_(std::move(query)) {}

    std::string path_;
    std::string query_;  // as sent (percent-encoded), "" when there is none
};

// The decoded path of `target`, or "" when it does not parse (no route has the empty path).
std::string path_of(std::string_view target);

// The whole of `text` as a decimal integer; nullopt for anything else (signs other than '-',
// spaces, trailing characters, out of range).
std::optional<std::int64_t> integer_of(std::string_view text);

// A mission or session id as a path segment or query value writes it: an integer >= 1.
std::optional<std::int64_t> parse_id(std::string_view text);

}  // namespace server
