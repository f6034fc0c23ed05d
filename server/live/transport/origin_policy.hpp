#pragma once
// Which web pages may open the WebSocket or call the API: the defence against a page on another
// site steering the swarm through a visitor's browser (cross-site WebSocket hijacking) and against
// DNS rebinding (a foreign name that resolves to loopback still carries its foreign Origin).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace server {

// The one loopback test of the server: "localhost", any 127.0.0.0/8 address and ::1, the IPv6
// one with or without brackets ("::1" as --host takes it, "[::1]" as a URL writes it).
bool is_loopback_host(std::string_view host);

// `host` as the host part of a URL: an IPv6 address in brackets, anything else as it is.
std::string host_for_url(const std::string& host);

// The origin of an http(s) URL as a browser sends it in an Origin header: scheme://host[:port] in
// lower case, without the scheme's default port; the text in lower case when it is no such URL.
std::string origin_of(std::string_view url);

// Why `origin` cannot be an allowed origin (--allow-origin): it must be scheme://host[:port] with
// scheme http or https and no path, query or user; nullopt when it is one.
std::optional<std::string> origin_problem(std::string_view origin);

class OriginPolicy {
public:
    // Allowed: pages served from a loopback host (localhost, 127.0.0.0/8, [::1]) on any port,
    // from `bound_host`:`port` (the server's own origin), and the origins listed in `extra`
    // exactly as a browser sends them ("http://console.example:8080"). `scheme` is the server's
    // own: "https" when it speaks TLS.
    OriginPolicy(const std::string& bound_host, std::uint16_t port, std::vector<std::string> extra,
                 const std::string& scheme = "http");

    // `origin` is the request's Origin header, empty when it has none. Requests without one come
    // from programs rather than browser pages (browsers always send it on a WebSocket upgrade),
    // and are allowed: the token, not the Origin, guards them.
    bool allows(std::string_view origin) const;

private:
    std::string own_origin_;
    std::vector<std::string> extra_;
};

}  // namespace server
