#pragma once
// The Foxglove WebSocket protocol, version 1 (subprotocol "foxglove.websocket.v1", also offered
// under its newer name "foxglove.sdk.v1"): the messages swarmpilot sends built, the ones it
// accepts parsed (PROTOCOL.md "Foxglove"). What the swarm publishes on its channels is in
// foxglove_topics.hpp. Nothing here throws on bad input: a parse gives a message or an error
// whose text names the field.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace proto::foxglove {

inline constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";
inline constexpr std::string_view kSdkSubprotocol = "foxglove.sdk.v1";

// Limits on what one client may set up (each refused past it with a status error).
inline constexpr std::size_t kMaxSubscriptions = 64;
inline constexpr std::size_t kMaxClientChannels = 16;
inline constexpr std::size_t kMaxTopicBytes = 256;

// The subprotocol to answer a Sec-WebSocket-Protocol offer ("a, b, c") with: the first of ours
// that the client lists; nullopt when it lists none (the connection speaks the native protocol).
std::optional<std::string> choose_subprotocol(std::string_view offered);

// --- sent by the server ------------------------------------------------------------------------

struct Channel {
    std::uint32_t id = 0;
    std::string topic;
    std::string encoding;     // "json"
    std::string schema_name;  // "foxglove.PointCloud", ...
    std::string schema;       // the JSON Schema text
    std::string schema_encoding = "jsonschema";
};

struct ServerInfo {
    std::string name;
    std::vector<std::string> capabilities;  // "time", "clientPublish"
    std::vector<std::string> supported_encodings;
    std::vector<std::pair<std::string, std::string>> metadata;
    std::string session_id;
};

enum class StatusLevel { info = 0, warning = 1, error = 2 };

std::string make_server_info(const ServerInfo& info);
std::string make_status(StatusLevel level, std::string_view message);
std::string make_advertise(const std::vector<Channel>& channels);

// Binary: opcode 0x01, subscription id, log time (ns), payload.
std::string make_message_data(std::uint32_t subscription, std::uint64_t log_time_ns,
                              std::string_view payload);
// Binary: opcode 0x02, the server's time (ns).
std::string make_time(std::uint64_t time_ns);

// --- sent by the client ------------------------------------------------------------------------

struct Subscription {
    std::uint32_t id = 0;
    std::uint32_t channel = 0;
};
struct Subscribe {
    std::vector<Subscription> subscriptions;
};
struct Unsubscribe {
    std::vector<std::uint32_t> subscriptions;
};
struct ClientChannel {
    std::uint32_t id = 0;
    std::string topic;
    std::string encoding;
    std::string schema_name;
};
struct ClientAdvertise {
    std::vector<ClientChannel> channels;
};
struct ClientUnadvertise {
    std::vector<std::uint32_t> channels;
};
// Binary: opcode 0x01, the client channel id, the payload.
struct ClientMessageData {
    std::uint32_t channel = 0;
    std::string payload;
};
// An operation of the protocol that swarmpilot does not offer (parameters, services, assets,
// the connection graph): answered with a status error naming it.
struct Unsupported {
    std::string op;
};

using ClientMessage = std::variant<Subscribe, Unsubscribe, ClientAdvertise, ClientUnadvertise,
                                   ClientMessageData, Unsupported>;

struct ParseError {
    std::string message;  // "subscribe.subscriptions[0].channelId: must be an integer >= 0"
};
using ParseResult = std::variant<ClientMessage, ParseError>;

// A text message: JSON with an `op`. Never throws.
ParseResult parse_text(std::string_view text) noexcept;
// A binary message: an opcode byte, then its fields. Never throws.
ParseResult parse_binary(std::string_view bytes) noexcept;

}  // namespace proto::foxglove
