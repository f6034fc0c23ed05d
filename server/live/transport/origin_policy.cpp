#include "live/transport/origin_policy.hpp"

#include <algorithm>
#include <boost/asio/ip/address.hpp>
#include <boost/url/parse.hpp>
#include <cctype>

namespace server {
namespace {

std::string lower(std::string_view text) {
    std::string out(text);
    std::transform(out.begin(), out.end(), out.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return out;
}

// The host of an Origin ("scheme://host[:port]", scheme http or https, nothing else), as written
// there ("[::1]" keeps its brackets); nullopt for another shape.
std::optional<std::string> host_of(std::string_view origin) {
    const auto url = boost::urls::parse_absolute_uri(origin);
    if (!url || url->has_userinfo() || !url->encoded_path().empty() || url->has_query())
        return std::nullopt;
    const auto scheme = url->scheme_id();
    if (scheme != boost::urls::scheme::http && scheme != boost::urls::scheme::https)
        return std::nullopt;
    return std::string(url->encoded_host());
}

}  // namespace

bool is_loopback_host(std::string_view host) {
    if (host.size() >= 2 && host.front() == '[' && host.back() == ']')
        host = host.substr(1, host.size() - 2);
    if (lower(host) == "localhost")
        return true;
    boost::system::error_code ec;
    const auto address = boost::asio::ip::make_address(std::string(host), ec);
    return !ec && address.is_loopback();
}

std::string host_for_url(const std::string& host) {
    return host.find(':') != std::string::npos ? "[" + host + "]" : host;
}

std::optional<std::string> origin_problem(std::string_view origin) {
    const auto host = host_of(lower(origin));
    if (host && !host->empty())
        return std::nullopt;
    return "must be an origin as a browser sends it, http(s)://HOST[:PORT] with no path (such "
           "as http://console.example:8080), got '" +
           std::string(origin.substr(0, 200)) + "'";
}

OriginPolicy::OriginPolicy(const std::string& bound_host, std::uint16_t port,
                           std::vector<std::string> extra, const std::string& scheme)
    : own_origin_(scheme + "://" + lower(host_for_url(bound_host)) + ":" + std::to_string(port)) {
    for (auto& origin : extra)
        extra_.push_back(lower(origin));
}

std::string origin_of(std::string_view url) {
    const auto parsed = boost::urls::parse_absolute_uri(url);
    if (!parsed)
        return lower(url);
    const auto scheme = parsed->scheme_id();
    std::string origin =
        lower(std::string(parsed->scheme()) + "://" + std::string(parsed->encoded_host()));
    const auto port = parsed->port();
    const bool implied = (scheme == boost::urls::scheme::http && port == "80") ||
                         (scheme == boost::urls::scheme::https && port == "443");
    if (parsed->has_port() && !implied)
        origin += ":" + std::string(port);
    return origin;
}

bool OriginPolicy::allows(std::string_view origin) const {
    if (origin.empty())
        return true;
    const std::string normal = lower(origin);
    if (normal == own_origin_ || std::find(extra_.begin(), extra_.end(), normal) != extra_.end()) {
        return true;
    }
    const auto host = host_of(normal);
    return host && is_loopback_host(*host);
}

}  // namespace server
