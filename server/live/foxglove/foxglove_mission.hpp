#pragma once
// The mission a Foxglove client watches (PROTOCOL.md "Foxglove"), wherever it runs: on this
// server, or on a node of the cluster that an edge reaches over NATS. FoxgloveConnection speaks
// to this interface only, so that a Foxglove client of an edge gets what one of a node gets.
// Who may join is decided by admit_foxglove, on the node that owns the mission.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "live/missions/mission.hpp"

namespace server {

class Hub;

class FoxgloveMission {
public:
    virtual ~FoxgloveMission() = default;
    virtual const proto::MissionInfo& info() const = 0;
    virtual const sim::Scenario& scenario() const = 0;
    // `member` (its `foxglove` set) joins; what the mission sends goes to member.client. `gone`
    // (any thread) runs when the mission has gone with its node, with the reason.
    virtual void join(MissionMember member, std::function<void(const std::string&)> gone) = 0;
    virtual void leave(std::int64_t client) = 0;
    // An operator's published command: takes a free pilot seat (Mission::receive_teleop).
    virtual void teleop(std::int64_t client, const proto::Command& command) = 0;
};

// A mission of this server.
std::shared_ptr<FoxgloveMission> local_foxglove_mission(std::shared_ptr<Mission> mission);

// Whether a Foxglove client may watch a mission: `mission_text` as in ?mission= (nullopt: the
// default mission), `token` as in ?token= (nullopt: an observer; wrong: refused).
struct FoxgloveAdmission {
    std::shared_ptr<FoxgloveMission> mission;  // null when refused
    bool operator_role = false;
    // 404 no such mission, 403 not the operator token, 429 too many wrong tokens from the
    // client's address (token_throttle.hpp), 502/504 a node's fault
    int status = 200;
    std::string error;  // why, for the refusal's body
};
// For a mission of this server; `address` is the client's (its IP, or "an edge" relayed).
FoxgloveAdmission admit_foxglove(Hub& hub, const std::optional<std::string>& mission_text,
                                 const std::optional<std::string>& token,
                                 const std::string& address);

}  // namespace server
