#pragma once
// What the command line checks of a server's options before it starts one. cli/ sees the live
// server through the composition root alone (http_server.hpp, server_options.hpp, build_id.hpp
// and this header); the rules themselves stay with the part that enforces them. Each check
// returns why the value cannot be used, or nullopt when it can.
#include <optional>
#include <string>
#include <string_view>

namespace server::option_checks {

// --operator-token: 16-128 of [A-Za-z0-9-._~] (operator_token.hpp).
std::optional<std::string> operator_token(std::string_view token);
// A fresh operator token when none is given: 128 bits from the operating system.
std::string new_operator_token();
// --allow-origin: scheme://host[:port], http or https (transport/origin_policy.hpp).
std::optional<std::string> origin(std::string_view origin);
// --node-name, --edge-name: one NATS subject token (cluster/nats_link.hpp).
std::optional<std::string> cluster_name(std::string_view name);
// edge --advertise: an http(s) URL ending in "/" (cluster/nats_link.hpp).
std::optional<std::string> advertised_url(std::string_view url);
// --host: whether the server stays on this machine (localhost, 127.0.0.0/8, ::1).
bool is_loopback_host(std::string_view host);

}  // namespace server::option_checks
