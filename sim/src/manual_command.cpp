#include "sim/manual_command.hpp"

#include <cmath>
#include <sstream>

namespace sim {
namespace {

std::string check_fraction(const char* name, double value) {
    if (!std::isfinite(value))
        return std::string(name) + ": must be finite";
    if (std::abs(value) >= 1.0) {
        std::ostringstream out;
        out << name << ": must be within (-1, 1), got " << value;
        return out.str();
    }
    return "";
}

}  // namespace

std::string validate_command(const ManualCommand& command) {
    if (auto e = check_fraction("d_speed", command.d_speed); !e.empty())
        return e;
    if (auto e = check_fraction("d_zones", command.d_zones); !e.empty())
        return e;
    if (!std::isfinite(command.d_angle_deg))
        return "d_angle_deg: must be finite";
    if (std::abs(command.d_angle_deg) > kMaxCommandAngleDeg) {
        std::ostringstream out;
        out << "d_angle_deg: must be within [-45, 45], got " << command.d_angle_deg;
        return out.str();
    }
    return "";
}

ManualCommand merge_commands(const ManualCommand& first, const ManualCommand& second) {
    return {(1.0 + first.d_speed) * (1.0 + second.d_speed) - 1.0,
            (1.0 + first.d_zones) * (1.0 + second.d_zones) - 1.0,
            first.d_angle_deg + second.d_angle_deg};
}

void TickCommands::add(const ManualCommand& command, std::optional<int> group) {
    ManualCommand& merged = by_address_[group.value_or(-1)];
    merged = merge_commands(merged, command);
}

ManualCommand TickCommands::for_group(int group) const {
    const auto all = by_address_.find(-1), own = by_address_.find(group);
    if (all == by_address_.end())
        return own == by_address_.end() ? ManualCommand{} : own->second;
    return own == by_address_.end() ? all->second : merge_commands(all->second, own->second);
}

std::vector<AddressedCommand> TickCommands::addressed() const {
    std::vector<AddressedCommand> out;
    for (const auto& [address, command] : by_address_)
        out.push_back({command, address < 0 ? std::nullopt : std::optional<int>(address)});
    return out;
}

}  // namespace sim
