#include "live/operator_access.hpp"

#include "live/hub.hpp"
#include "live/operator_token.hpp"
#include "live/token_throttle.hpp"

#include <algorithm>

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

TokenCheck check_operator_token(Hub& hub, std::string_view presented, TokenVia via,
                                const std::string& address) {
    const auto now = TokenThrottle::Clock::now();
    const auto k = static_cast<std::size_t>(via);
    if (hub.token_throttle().wait_s(address, now) > 0) {
        hub.metrics().token_throttled[k].fetch_add(1);
        return TokenCheck::throttled;
    }
    if (tokens_equal(presented, hub.options().operator_token))
        return TokenCheck::accepted;
    hub.metrics().token_refused[k].fetch_add(1);
    hub.token_throttle().wrong(address, now);
    return TokenCheck::wrong;
}

std::string token_refusal(Hub& hub, TokenCheck check, const std::string& address) {
    if (check != TokenCheck::throttled)
        return "not the operator token";
    const int wait = hub.token_throttle().wait_s(address, TokenThrottle::Clock::now());
    return "too many wrong tokens from this address; try again in " +
           std::to_string(std::max(wait, 1)) + " s";
}

std::shared_ptr<Mission> mission_asked(Hub& hub, std::optional<std::int64_t> id) {
    return id ? hub.missions().find(*id) : hub.missions().default_mission();
}

}  // namespace server
