#include "db/replay_cursor.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "db/keyframe.hpp"

namespace db {

ReplayCursor::ReplayCursor(SessionLog log, KeyframeLoader load_keyframe,
                           sim::SimulationOptions options)
    : log_(std::move(log)),
      load_keyframe_(std::move(load_keyframe)),
      options_(std::move(options)),
      scenario_(sim::parse_scenario(log_.session.scenario_json, "recorded scenario")) {
    scenario_.seed = log_.session.seed;
    if (log_.session.model != sim::kModelVersion) {
        throw sim::ScenarioError(
            "recorded with simulation model " + std::to_string(log_.session.model) +
            ", this build simulates model " + std::to_string(sim::kModelVersion) +
            " (solid robots, eq. 10 only with an angle command): it cannot be replayed exactly");
    }
    if (log_.session.robots != 0 && log_.session.robots != scenario_.swarm.count) {
        throw sim::ScenarioError(
            "recorded scenario: the session has " + std::to_string(log_.session.robots) +
            " robots, its scenario text " + std::to_string(scenario_.swarm.count));
    }
    simulation_ = std::make_unique<sim::Simulation>(scenario_, options_);
    check_hash();
}

void ReplayCursor::seek(std::uint64_t target) {
    target = std::min(target, last_tick());
    // Step on from where the cursor is when no keyframe lies between here and there.
    const auto keyframe_after_here =
        std::upper_bound(log_.keyframe_ticks.begin(), log_.keyframe_ticks.end(), tick());
    const bool step_on = tick() <= target && (keyframe_after_here == log_.keyframe_ticks.end() ||
                                              *keyframe_after_here > target);
    if (!step_on)
        restart_before(target);
    while (tick() < target && step()) {
    }
}

bool ReplayCursor::step() {
    if (tick() >= last_tick())
        return false;
    apply_link_events(tick());
    simulation_->step(command_for(tick() + 1));
    check_hash();
    return true;
}

void ReplayCursor::restart_before(std::uint64_t target) {
    // Strictly before: at least one step follows, so that what the robots decided in that tick
    // (mu, the rule), which a keyframe does not hold, is there as it was live.
    if (target == 0) {
        simulation_ = std::make_unique<sim::Simulation>(scenario_, options_);
        check_hash();
        return;
    }
    auto it = std::upper_bound(log_.keyframe_ticks.begin(), log_.keyframe_ticks.end(), target - 1);
    while (it != log_.keyframe_ticks.begin()) {
        --it;
        const auto state = decode_keyframe(load_keyframe_(*it), simulation_->robots().size());
        if (state && state->tick == *it && simulation_->restore(*state)) {
            check_hash();
            return;
        }
    }
    // No usable keyframe: from the very beginning.
    simulation_ = std::make_unique<sim::Simulation>(scenario_, options_);
    check_hash();
}

void ReplayCursor::apply_link_events(std::uint64_t tick) {
    const auto first =
        std::lower_bound(log_.events.begin(), log_.events.end(), tick,
                         [](const RecordedEvent& e, std::uint64_t t) { return e.tick < t; });
    for (auto it = first; it != log_.events.end() && it->tick == tick; ++it) {
        if (it->kind != "links")
            continue;
        const auto payload = nlohmann::json::parse(it->payload, nullptr, false);
        if (!payload.is_object() || !payload["robots"].is_array())
            continue;
        const bool up = payload.value("up", true);
        for (const auto& robot : payload["robots"]) {
            if (robot.is_number_integer())
                simulation_->set_link(robot.get<int>(), up);
        }
    }
}

sim::ManualCommand ReplayCursor::command_for(std::uint64_t tick) const {
    // Merged in the order they arrived, as the mission merged them.
    sim::ManualCommand merged;
    const auto first =
        std::lower_bound(log_.commands.begin(), log_.commands.end(), tick,
                         [](const RecordedCommand& c, std::uint64_t t) { return c.tick < t; });
    for (auto it = first; it != log_.commands.end() && it->tick == tick; ++it)
        merged = sim::merge_commands(merged, it->command);
    return merged;
}

void ReplayCursor::check_hash() {
    const auto it = std::lower_bound(log_.hashes.begin(), log_.hashes.end(), tick(),
                                     [](const std::pair<std::uint64_t, std::uint64_t>& h,
                                        std::uint64_t t) { return h.first < t; });
    if (it == log_.hashes.end() || it->first != tick())
        return;
    ++hashes_checked_;
    const auto actual = simulation_->state_hash();
    if (actual != it->second && !divergence_)
        divergence_ = Divergence{tick(), it->second, actual};
}

}  // namespace db
