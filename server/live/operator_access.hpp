#pragma once
// Who may steer, and which mission a client means, decided in one place for every way in: a
// native hello (on a node or relayed from an edge), a Foxglove upgrade and the HTTP API each ask
// here. Every refused token is counted by the way it came
// (swarmpilot_operator_token_refused_total{via}), so that a client guessing the token shows in
// /metrics whichever door it tries.
#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>

namespace server {

class Hub;
class Mission;

enum class TokenVia { native, foxglove, api };
inline constexpr std::size_t kTokenViaCount = 3;

// "native", "foxglove", "api": the metric's label.
std::string_view token_via_name(TokenVia via);

// True when `presented` is the operator token (compared in constant time); a refusal is counted.
bool is_operator_token(Hub& hub, std::string_view presented, TokenVia via);

// The mission a client asks for: `id`, or the default mission when it names none; nullptr when
// there is no such mission.
std::shared_ptr<Mission> mission_asked(Hub& hub, std::optional<std::int64_t> id);

}  // namespace server
