#pragma once
// The replay cursor (ARCHITECTURE.md section 5): a recorded session re-simulated on demand. A seek
// restores the nearest keyframe before the tick and steps from there with the recorded
// commands and link changes; every step is checked against the stored state hash, and the first
// mismatch is kept as the session's divergence.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "db/session_store.hpp"
#include "sim/simulation.hpp"

namespace db {

struct Divergence {
    std::uint64_t tick = 0;
    std::uint64_t expected = 0;  // the stored hash
    std::uint64_t actual = 0;    // the replay's
};

// The keyframe bytes of the session at `tick` ("" when missing).
using KeyframeLoader = std::function<std::string(std::uint64_t tick)>;

class ReplayCursor {
public:
    // Starts at tick 0. Throws sim::ScenarioError when the recorded scenario does not load or was
    // recorded under another simulation model (sim::kModelVersion), RecordingError when a link
    // change names a robot the session does not have.
    ReplayCursor(SessionLog log, KeyframeLoader load_keyframe, sim::SimulationOptions options = {});
    ReplayCursor(const ReplayCursor&) = delete;
    ReplayCursor& operator=(const ReplayCursor&) = delete;

    std::uint64_t tick() const { return simulation_->tick(); }
    std::uint64_t last_tick() const { return log_.session.last_tick; }

    // Moves to min(tick, last_tick()).
    void seek(std::uint64_t tick);
    // One tick forward; false (and nothing changes) at last_tick().
    bool step();

    const sim::Simulation& simulation() const { return *simulation_; }
    const SessionLog& log() const { return log_; }
    const std::optional<Divergence>& divergence() const { return divergence_; }
    std::uint64_t hashes_checked() const { return hashes_checked_; }

private:
    void restart_before(std::uint64_t tick);
    void check_link_changes() const;
    void apply_link_changes(std::uint64_t tick);
    // The link panel's changes recorded at `tick`, applied before that tick's step.
    void apply_link_conditions(std::uint64_t tick);
    // After a restore at `tick`: the conditions in force then (the last change before it, else
    // the scenario's).
    void restore_link_conditions(std::uint64_t tick);
    sim::TickCommands commands_for(std::uint64_t tick) const;
    void check_hash();

    SessionLog log_;
    KeyframeLoader load_keyframe_;
    sim::SimulationOptions options_;
    sim::Scenario scenario_;
    std::unique_ptr<sim::Simulation> simulation_;
    std::optional<Divergence> divergence_;
    std::uint64_t hashes_checked_ = 0;
};

}  // namespace db
