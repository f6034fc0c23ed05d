#include "live/operator_access.hpp"

#include "live/hub.hpp"
#include "live/operator_token.hpp"

namespace server {

std::string_view token_via_name(TokenVia via) {
    switch (via) {
        case TokenVia::native:
            return "native";
        case TokenVia::foxglove:
            return "foxglove";
        case TokenVia::api:
            return "api";
    }
    return "native";
}

bool is_operator_token(Hub& hub, std::string_view presented, TokenVia via) {
    if (tokens_equal(presented, hub.options().operator_token))
        return true;
    hub.metrics().token_refused[static_cast<std::size_t>(via)].fetch_add(1);
    return false;
}

std::shared_ptr<Mission> mission_asked(Hub& hub, std::optional<std::int64_t> id) {
    return id ? hub.missions().find(*id) : hub.missions().default_mission();
}

}  // namespace server
