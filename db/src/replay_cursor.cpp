#include "db/replay_cursor.hpp"

#include <algorithm>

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
    check_link_changes();
    simulation_ = std::make_unique<sim::Simulation>(scenario_, options_);
    check_hash();
}

void ReplayCursor::check_link_changes() const {
    const auto count = static_cast<std::int64_t>(scenario_.swarm.count);
    for (const auto& [tick, change] : log_.link_changes) {
        for (const auto robot : change.robots) {
            if (robot >= count) {
                throw RecordingError("session " + std::to_string(log_.session.id) +
                                     ", event at tick " + std::to_string(tick) +
                                     ": links: no robot " + std::to_string(robot) +
                                     " (the session has " + std::to_string(count) + ")");
            }
        }
    }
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
    apply_link_changes(tick());
    apply_link_conditions(tick());
    simulation_->step(commands_for(tick() + 1).addressed());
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
            restore_link_conditions(*it);
            check_hash();
            return;
        }
    }
    // No usable keyframe: from the very beginning.
    simulation_ = std::make_unique<sim::Simulation>(scenario_, options_);
    check_hash();
}

void ReplayCursor::apply_link_changes(std::uint64_t tick) {
    const auto first =
        std::lower_bound(log_.link_changes.begin(), log_.link_changes.end(), tick,
                         [](const RecordedLinkChange& c, std::uint64_t t) { return c.tick < t; });
    for (auto it = first; it != log_.link_changes.end() && it->tick == tick; ++it) {
        for (const auto robot : it->change.robots)
            simulation_->set_link(static_cast<int>(robot), it->change.up);
    }
}

void ReplayCursor::apply_link_conditions(std::uint64_t tick) {
    for (const auto& change : log_.link_conditions) {
        if (change.tick == tick)
            simulation_->set_link_conditions(change.conditions);
    }
}

void ReplayCursor::restore_link_conditions(std::uint64_t tick) {
    const auto& link = scenario_.control.link;
    if (!link)
        return;
    sim::LinkConditions conditions{link->loss, link->uplink, link->downlink};
    for (const auto& change : log_.link_conditions) {
        if (change.tick < tick)
            conditions = change.conditions;
    }
    simulation_->set_link_conditions(conditions);
}

sim::TickCommands ReplayCursor::commands_for(std::uint64_t tick) const {
    // Merged per group in the order they arrived, as the mission merged them. A group the
    // scenario does not have was never accepted live: such a row cannot replay.
    sim::TickCommands merged;
    const auto first =
        std::lower_bound(log_.commands.begin(), log_.commands.end(), tick,
                         [](const RecordedCommand& c, std::uint64_t t) { return c.tick < t; });
    for (auto it = first; it != log_.commands.end() && it->tick == tick; ++it) {
        std::optional<int> group;
        if (it->group) {
            const int index = sim::group_index(scenario_.swarm, *it->group);
            if (index < 0)
                throw std::runtime_error("session " + std::to_string(log_.session.id) +
                                         ": a command at tick " + std::to_string(tick) +
                                         " names no group of its scenario: " + *it->group);
            group = index;
        }
        merged.add(it->command, group);
    }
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
