#pragma once
// What one can do with a recorded session besides watching it: verify it, plot it, export it.
// Used by `swarmpilot sessions` and by the HTTP API. Each re-simulates with the replay cursor.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>

#include "db/replay_cursor.hpp"
#include "db/session_store.hpp"

namespace server {

// Progress: ticks done of ticks in all.
using Progress = std::function<void(std::uint64_t done, std::uint64_t total)>;

struct VerifyReport {
    std::uint64_t last_tick = 0;
    std::uint64_t hashes_checked = 0;
    std::optional<db::Divergence> divergence;
};

// A cursor over session `id` that reads keyframes from `store`; nullptr when there is no such
// session. Throws sim::ScenarioError when the recorded scenario does not load.
std::unique_ptr<db::ReplayCursor> open_cursor(db::SessionStore& store, std::int64_t id);

// Re-simulates from tick 0 to the last stored tick, checking every hash.
std::optional<VerifyReport> verify_session(db::SessionStore& store, std::int64_t id,
                                           const Progress& progress = {});

// The per-tick series for plots (JSON: every, tick, mean_mu, min_mu, polarization,
// largest_group_fraction, wall_contacts, robot_contacts; verified, hashes_checked and
// divergence_tick from the re-simulation), one sample every `every` ticks, at most about 2,000
// samples; computed once and cached in the store once the session has ended.
std::optional<std::string> session_series(db::SessionStore& store, std::int64_t id);

// Writes trajectories.csv (tick,robot,x,y,heading,speed,mu,link) every `every` ticks.
bool export_session_csv(db::SessionStore& store, std::int64_t id, int every,
                        const std::filesystem::path& out, const Progress& progress = {});

// The session row as a JSON object (for the API and `sessions show`).
nlohmann::json session_json(const db::SessionRecord& session);

}  // namespace server
