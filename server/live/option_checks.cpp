#include "live/option_checks.hpp"

#include "live/cluster/nats_link.hpp"
#include "live/operator_token.hpp"
#include "live/transport/origin_policy.hpp"

namespace server::option_checks {

std::optional<std::string> operator_token(std::string_view token) {
    return operator_token_problem(token);
}

std::string new_operator_token() {
    return generate_operator_token();
}

std::optional<std::string> origin(std::string_view origin) {
    return origin_problem(origin);
}

std::optional<std::string> cluster_name(std::string_view name) {
    return cluster_name_problem(name);
}

std::optional<std::string> advertised_url(std::string_view url) {
    return advertised_url_problem(url);
}

bool is_loopback_host(std::string_view host) {
    return server::is_loopback_host(host);
}

}  // namespace server::option_checks
