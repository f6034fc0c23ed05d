#include "sim/script_pilot.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace sim {

namespace {

double field_or_zero(const nlohmann::json& line, const char* key, std::size_t number) {
    if (!line.contains(key))
        return 0.0;
    if (!line[key].is_number()) {
        throw std::invalid_argument("line " + std::to_string(number) + ": " + key +
                                    ": must be a number");
    }
    return line[key].get<double>();
}

// The group a line names: -1 for none (every group).
int group_of(const nlohmann::json& line, const SwarmDef& swarm, const std::string& where) {
    if (!line.contains("group"))
        return -1;
    const auto& name = line["group"];
    const int index = name.is_string() ? group_index(swarm, name.get<std::string>()) : -1;
    if (index < 0) {
        std::string known;
        for (const auto& g : group_names(swarm))
            known += (known.empty() ? "" : ", ") + g;
        throw std::invalid_argument(where + "group: names no group of the scenario (" + known +
                                    "), got " + name.dump());
    }
    return index;
}

}  // namespace

ScriptPilot::ScriptPilot(const std::string& jsonl_text, const SwarmDef& swarm) {
    std::istringstream in(jsonl_text);
    std::string text;
    for (std::size_t number = 1; std::getline(in, text); ++number) {
        if (text.find_first_not_of(" \t\r") == std::string::npos)
            continue;
        const auto line = nlohmann::json::parse(text, nullptr, false);
        const std::string where = "line " + std::to_string(number) + ": ";
        if (!line.is_object())
            throw std::invalid_argument(where + "must be a JSON object");
        for (const auto& item : line.items()) {
            const auto& k = item.key();
            if (k != "tick" && k != "d_speed" && k != "d_zones" && k != "d_angle_deg" &&
                k != "group") {
                throw std::invalid_argument(where + k + ": unknown key");
            }
        }
        if (!line.contains("tick") || !line["tick"].is_number_unsigned()) {
            throw std::invalid_argument(where + "tick: must be a whole number >= 0");
        }
        const ManualCommand command{field_or_zero(line, "d_speed", number),
                                    field_or_zero(line, "d_zones", number),
                                    field_or_zero(line, "d_angle_deg", number)};
        if (auto problem = validate_command(command); !problem.empty()) {
            throw std::invalid_argument(where + problem);
        }
        const auto tick = line["tick"].get<std::uint64_t>();
        auto& of_tick = commands_[tick];
        const auto [it, fresh] = of_tick.try_emplace(group_of(line, swarm, where), command);
        if (!fresh)
            it->second = merge_commands(it->second, command);
    }
}

std::optional<ManualCommand> ScriptPilot::command(const SwarmView& view) {
    const auto it = commands_.find(view.tick);
    if (it == commands_.end() || !it->second.contains(-1))
        return std::nullopt;
    return it->second.at(-1);
}

std::vector<AddressedCommand> ScriptPilot::commands(const SwarmView& view) {
    std::vector<AddressedCommand> out;
    const auto it = commands_.find(view.tick);
    if (it == commands_.end())
        return out;
    for (const auto& [group, command] : it->second)
        out.push_back({command, group < 0 ? std::nullopt : std::optional<int>(group)});
    return out;
}

}  // namespace sim
