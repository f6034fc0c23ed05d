#pragma once
// Scripted operators for headless runs (ARCHITECTURE.md section 3). They stand in for the person at
// the console: they see only what the console shows (SwarmView) and steer only by broadcast.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "sim/headless_run.hpp"

namespace sim {

// Follows a scenario's route: at a fixed command rate it turns the swarm's mean heading toward
// the next waypoint and moves the zone scale toward that waypoint's, one bounded step per
// command, and moves on once the centroid is within `arrive_m` of the waypoint.
class RoutePilot : public Pilot {
public:
    struct Params {
        // Commands per second: the console's rate while a key is held. Tuned on seeds 1-20 with
        // solid robots (10 Hz got 9 of 20 through Fig. 6 with 9 links down, 15 Hz 14 of 20).
        double command_hz = 15;
        double gain = 0.3;            // d_angle per degree of heading error
        double max_angle_deg = 20;    // |d_angle_deg| per command, <= 45
        double max_zone_step = 0.01;  // |d_zones| per command, < 1
        double arrive_m = 1.5;        // m: waypoint reached
    };

    RoutePilot(std::vector<Waypoint> route, double dt);
    RoutePilot(std::vector<Waypoint> route, double dt, Params params);
    std::optional<ManualCommand> command(const SwarmView& view) override;
    std::size_t waypoint() const { return next_; }

private:
    std::vector<Waypoint> route_;
    Params params_;
    std::uint64_t period_ticks_;
    std::size_t next_ = 0;
};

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
