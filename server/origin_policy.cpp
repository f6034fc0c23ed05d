#include "origin_policy.hpp"

#include <algorithm>
#include <cctype>

namespace server {
namespace {

std::string lower(std::string_view text) {
    std::string out(text);
    std::transform(out.begin(), out.end(), out.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return out;
}

// The host of "scheme://host[:port]", lower case, or "" when the origin has another shape.
std::string host_of(std::string_view origin) {
    const auto scheme_end = origin.find("://");
    if (scheme_end == std::string_view::npos)
        return "";
    const auto scheme = lower(origin.substr(0, scheme_end));
    if (scheme != "http" && scheme != "https")
        return "";
    std::string_view rest = origin.substr(scheme_end + 3);
    if (rest.find_first_of("/?#@") != std::string_view::npos)
        return "";  // an Origin is scheme, host and port only
    if (rest.starts_with("[")) {
        const auto close = rest.find(']');
        return close == std::string_view::npos ? "" : lower(rest.substr(0, close + 1));
    }
    return lower(rest.substr(0, rest.find(':')));
}

bool is_loopback_host(const std::string& host) {
    if (host == "localhost" || host == "[::1]")
        return true;
    if (!host.starts_with("127."))
        return false;
    return std::all_of(host.begin(), host.end(),
                       [](char c) { return c == '.' || (c >= '0' && c <= '9'); });
}

}  // namespace

OriginPolicy::OriginPolicy(std::string bound_host, std::uint16_t port,
                           std::vector<std::string> extra)
    : own_origin_("http://" + lower(bound_host) + ":" + std::to_string(port)) {
    for (auto& origin : extra)
        extra_.push_back(lower(origin));
}

bool OriginPolicy::allows(std::string_view origin) const {
    if (origin.empty())
        return true;
    const std::string normal = lower(origin);
    if (normal == own_origin_ || std::find(extra_.begin(), extra_.end(), normal) != extra_.end()) {
        return true;
    }
    return is_loopback_host(host_of(normal));
}

}  // namespace server
