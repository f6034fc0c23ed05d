#pragma once
// What a native control message of a mission means to a Foxglove client (PROTOCOL.md
// "Foxglove"): an error becomes a status message, an event a message on /swarm/events; welcome,
// acks and presence have no Foxglove counterpart. A mission sends one control message to every
// member as the same shared bytes, so the meaning is worked out once per message, not once per
// Foxglove client: the last few meanings are kept, keyed by the message itself.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "live/shared_bytes.hpp"
#include "proto/foxglove_protocol.hpp"

namespace server {

struct FoxgloveControl {
    enum class Kind { none, status, event };
    Kind kind = Kind::none;
    proto::foxglove::StatusLevel level = proto::foxglove::StatusLevel::error;  // a status's
    std::string status;                                                        // a status's text
    std::uint64_t tick = 0;                                                    // an event's tick
    std::string event_json;  // an event's /swarm/events payload (its time stamp is the client's)
};

// The status level of a native error code (its wire name): a warning for what the client can
// fix by waiting or by asking for the seat, else an error.
proto::foxglove::StatusLevel foxglove_level_of(std::string_view code);

// Thread-safe. The same `message` (the same shared bytes) gives the same object while it lives.
std::shared_ptr<const FoxgloveControl> foxglove_control_of(const SharedBytes& message);

}  // namespace server
