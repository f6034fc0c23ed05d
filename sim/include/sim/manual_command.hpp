#pragma once
// The operator's broadcast (paper section III-A, ARCHITECTURE.md section 2): speed and zone radii
// as fractional changes (eq. 6-9), heading as a relative angle that eq. 10 weighs by mu.
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace sim {

struct ManualCommand {
    double d_speed = 0.0;      // fraction: 0.02 speeds up by 2 %; |d_speed| < 1
    double d_zones = 0.0;      // fraction applied to all three radii; |d_zones| < 1
    double d_angle_deg = 0.0;  // degrees, counter-clockwise positive; |d_angle_deg| <= 45
};

inline constexpr double kMaxCommandAngleDeg = 45.0;

// A command for the robots of one group (an index into the scenario's groups, sim/scenario.hpp),
// or, without a group, for every group.
struct AddressedCommand {
    ManualCommand command;
    std::optional<int> group;
};

// "" when the command is acceptable, else what is wrong with which field, e.g.
// "d_angle_deg: must be within [-45, 45], got 50". Nothing is ever clamped into range.
std::string validate_command(const ManualCommand& command);

// Two commands that arrive within one tick act as one: angles add, factors multiply
// ((1 + a)(1 + b) - 1), so merging is associative and the order of arrival does not matter
// beyond rounding.
ManualCommand merge_commands(const ManualCommand& first, const ManualCommand& second);

// A tick's commands as they arrive, merged per address (every group, or one group) in the order
// they came: what a live mission applies and what its replay applies again, alike.
class TickCommands {
public:
    // Merges `command` into what `group` (nullopt: every group) was sent this tick.
    void add(const ManualCommand& command, std::optional<int> group);
    // What the robots of `group` obey: the commands to every group, then those to it.
    ManualCommand for_group(int group) const;
    // For Simulation::step: to every group first, then each group's, ascending.
    std::vector<AddressedCommand> addressed() const;
    bool empty() const { return by_address_.empty(); }

private:
    std::map<int, ManualCommand> by_address_;  // -1: every group
};

}  // namespace sim
