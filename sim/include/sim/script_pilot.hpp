#pragma once
// A scripted operator for headless runs that replays a file of commands (the route pilot, which
// flies like a person at the console, is sim/route_pilot.hpp).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "sim/headless_run.hpp"

namespace sim {

// Replays commands keyed by tick, from JSON lines {"tick", "d_speed", "d_zones", "d_angle_deg",
// "group"} (missing numbers are 0; without "group", to every group). Two lines for one tick and
// group are merged as ARCHITECTURE.md section 2 says.
class ScriptPilot : public Pilot {
public:
    // `swarm`: the groups a line may name. Throws std::invalid_argument naming the line and
    // field when a line is malformed, names no group of the swarm, or a command fails
    // validate_command().
    explicit ScriptPilot(const std::string& jsonl_text, const SwarmDef& swarm = {});
    // The commands of the tick to every group (what a pilot without groups sends).
    std::optional<ManualCommand> command(const SwarmView& view) override;
    std::vector<AddressedCommand> commands(const SwarmView& view) override;
    std::size_t size() const { return commands_.size(); }  // ticks with a command

private:
    // tick -> (group, or -1 for every group) -> the command
    std::map<std::uint64_t, std::map<int, ManualCommand>> commands_;
};

}  // namespace sim
