#include "study/trial_plan.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <tuple>

#include "study/trial_order.hpp"

namespace server {

using nlohmann::json;

std::vector<PlannedTrial> trial_plan(const StudyProtocol& protocol, std::int64_t ordinal) {
    std::vector<PlannedTrial> plan;
    for (const int c : protocol.training)
        plan.push_back({c, "training", 1, true});
    for (std::size_t b = 0; b < protocol.blocks.size(); ++b) {
        const StudyBlock& block = protocol.blocks[b];
        const int n = static_cast<int>(block.conditions.size());
        std::vector<int> row(static_cast<std::size_t>(n));
        for (int k = 0; k < n; ++k)
            row[static_cast<std::size_t>(k)] = k;
        // Each block deals its rows from its own seed, so blocks are balanced independently.
        if (block.order == StudyBlock::Order::williams)
            row = participant_order(n, ordinal, protocol.seed + b);
        for (int rep = 1; rep <= block.repetitions; ++rep) {
            for (const int k : row)
                plan.push_back(
                    {block.conditions[static_cast<std::size_t>(k)], block.name, rep, false});
        }
    }
    return plan;
}

std::string plan_json(const StudyProtocol& protocol, const std::vector<PlannedTrial>& plan) {
    json out = json::array();
    for (const auto& t : plan) {
        out.push_back(
            {{"condition", protocol.conditions[static_cast<std::size_t>(t.condition)].name},
             {"block", t.block},
             {"repetition", t.repetition},
             {"training", t.training}});
    }
    return out.dump();
}

namespace {

int condition_index(const StudyProtocol& protocol, const std::string& name) {
    for (std::size_t k = 0; k < protocol.conditions.size(); ++k) {
        if (protocol.conditions[k].name == name)
            return static_cast<int>(k);
    }
    return -1;
}

PlannedTrial read_entry(const StudyProtocol& protocol, const json& e, const std::string& where) {
    if (!e.is_object() || e.size() != 4 || !e.contains("condition") || !e.contains("block") ||
        !e.contains("repetition") || !e.contains("training"))
        throw StudyError(where + ": must be {condition, block, repetition, training}");
    if (!e["condition"].is_string() || !e["block"].is_string() ||
        !e["repetition"].is_number_integer() || !e["training"].is_boolean())
        throw StudyError(where +
                         ": condition and block are names, repetition a whole number, "
                         "training true or false");
    const int c = condition_index(protocol, e["condition"].get<std::string>());
    if (c < 0)
        throw StudyError(where + ".condition: no condition '" + e["condition"].get<std::string>() +
                         "' in the protocol");
    return {c, e["block"].get<std::string>(), e["repetition"].get<int>(),
            e["training"].get<bool>()};
}

// A block's trials, as a sorted list, to compare two plans block by block.
using Key = std::tuple<bool, std::string, int, int>;
std::vector<std::pair<std::string, std::vector<Key>>> by_block(const std::vector<PlannedTrial>& p) {
    std::vector<std::pair<std::string, std::vector<Key>>> blocks;
    for (const auto& t : p) {
        if (blocks.empty() || blocks.back().first != t.block)
            blocks.emplace_back(t.block, std::vector<Key>{});
        blocks.back().second.emplace_back(t.training, t.block, t.condition, t.repetition);
    }
    for (auto& [name, keys] : blocks)
        std::sort(keys.begin(), keys.end());
    return blocks;
}

}  // namespace

std::vector<PlannedTrial> parse_plan(const StudyProtocol& protocol, std::string_view json_text,
                                     const std::vector<PlannedTrial>* expected) {
    const json j = json::parse(json_text, nullptr, false);
    if (!j.is_array() || j.empty() || j.size() > 1000)
        throw StudyError("plan: must be a list of 1-1000 trials");
    std::vector<PlannedTrial> plan;
    for (std::size_t k = 0; k < j.size(); ++k)
        plan.push_back(read_entry(protocol, j[k], "plan[" + std::to_string(k) + "]"));
    if (expected && by_block(plan) != by_block(*expected))
        throw StudyError(
            "plan: must hold the same trials as the protocol's, block by block in "
            "the protocol's order, training first; only a block's order may change");
    return plan;
}

}  // namespace server
