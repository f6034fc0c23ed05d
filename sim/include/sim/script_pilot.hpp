#pragma once
// A scripted operator for headless runs that replays a file of commands (the route pilot, which
// flies like a person at the console, is sim/route_pilot.hpp).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "sim/headless_run.hpp"

namespace sim {

// Replays commands keyed by tick, from JSON lines {"tick", "d_speed", "d_zones", "d_angle_deg"}
// (missing fields are 0). Two lines for one tick are merged as ARCHITECTURE.md section 2 says.
class ScriptPilot : public Pilot {
public:
    // Throws std::invalid_argument naming the line and field when a line is malformed or a
    // command fails validate_command().
    explicit ScriptPilot(const std::string& jsonl_text);
    std::optional<ManualCommand> command(const SwarmView& view) override;
    std::size_t size() const { return commands_.size(); }

private:
    std::map<std::uint64_t, ManualCommand> commands_;
};

}  // namespace sim
