#pragma once
// Who may steer, and which mission a client means, decided in one place for every way in: a
// native hello (on a node or relayed from an edge), a Foxglove upgrade and the HTTP API each ask
// here. Every refused token is counted by the way it came
// (swarmpilot_operator_token_refused_total{via}), so that a client guessing the token shows in
// /metrics whichever door it tries; and the guesser is slowed (token_throttle.hpp), its tokens
// refused unread for a while (swarmpilot_operator_token_throttled_total{via}).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace server {

class Hub;
class Mission;

enum class TokenVia { native, foxglove, api };
inline constexpr std::size_t kTokenViaCount = 3;

// "native", "foxglove", "api": the metric's label.
std::string_view token_via_name(TokenVia via);

enum class TokenCheck {
    accepted,   // the operator token
    wrong,      // not it
    throttled,  // not compared: too many wrong tokens from this address of late
};

// Whether `presented`, from `address` (the client's IP, or "edge NAME" for a relayed client), is
// the operator token, compared in constant time; a refusal is counted by `via`.
TokenCheck check_operator_token(Hub& hub, std::string_view presented, TokenVia via,
                                const std::string& address);

// A refusal as a client reads it: "not the operator token", or when throttled how long to wait.
std::string token_refusal(Hub& hub, TokenCheck check, const std::string& address);

// The mission a client asks for: `id`, or the default mission when it names none; nullptr when
// there is no such mission.
std::shared_ptr<Mission> mission_asked(Hub& hub, std::optional<std::int64_t> id);

}  // namespace server
