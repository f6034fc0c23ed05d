#pragma once
// What the cluster carries for the Foxglove clients of edges (PROTOCOL.md "Cluster"): each tick's
// Foxglove extras (the swarm sample and the packed robot points, made once on the node), and the
// node's answer to an edge that asks whether a Foxglove client may join one of its missions.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "live/foxglove/foxglove_mission.hpp"
#include "live/missions/mission.hpp"

namespace server {

// A JSON line of the sample (its /swarm/metrics message and `time_ns`), a newline, then the
// packed points (binary).
std::string encode_foxglove_tick(const FoxgloveTick& tick);
// nullptr when the text does not read.
std::shared_ptr<const FoxgloveTick> decode_foxglove_tick(std::string_view text);

// An edge's question: {"mission": ID or null (the node's default), "token": T or null}.
struct FoxgloveJoinRequest {
    std::optional<std::int64_t> mission;
    std::optional<std::string> token;
};
std::string encode_foxglove_join(const FoxgloveJoinRequest& request);
std::optional<FoxgloveJoinRequest> decode_foxglove_join(std::string_view text);

// The node's answer: {"status", "error"} when refused, else {"status": 200, "operator",
// "mission": {"id", "name", "scenario", "tick_hz"}, "scenario_json": the scenario's own text}.
std::string encode_foxglove_admission(const FoxgloveAdmission& admission);
struct RelayedAdmission {
    int status = 502;
    std::string error;
    bool operator_role = false;
    proto::MissionInfo info;
    std::string scenario_json;
};
// A reply that does not read is a 502.
RelayedAdmission decode_foxglove_admission(std::string_view text);

}  // namespace server
