#pragma once
// A recorded session's measures, computed by re-simulating it (so they can be computed again at
// any time from the store alone): the metrics `swarmpilot run` reports for the same scenario, seed
// and commands (sim/run_meter.hpp measures both), and what an operator study analyses per trial
// besides. Every stored hash is checked on the way.
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>

#include "db/replay_cursor.hpp"
#include "db/session_store.hpp"
#include "review/session_review.hpp"
#include "sim/headless_run.hpp"

namespace server {

struct SessionMeasures {
    sim::RunReport run;                  // as metrics.json of `swarmpilot run`
    double least_group_fraction = 0;     // the largest group's share, least over the ticks, [0, 1]
    double mean_group_fraction = 0;      // ... mean over the ticks, [0, 1]
    double centroid_path_m = 0;          // length of the swarm centroid's path, m
    double links_down_s = 0;             // s with at least one robot's link down
    double under_loss_s = 0;             // s with a lossy radio (control.link)
    std::uint64_t heading_commands = 0;  // recorded commands that turn (d_angle_deg != 0)
    std::uint64_t speed_commands = 0;    // ... that change the speed
    std::uint64_t zone_commands = 0;     // ... that scale the zones
    std::uint64_t go_to_targets = 0;     // click-to-go targets set (it steers by turns)
    double dt = 0;                       // s a tick, the recorded scenario's
    std::uint64_t hashes_checked = 0;
    std::optional<db::Divergence> divergence;  // the replay left the recording here
};

// nullopt when there is no such session. Throws as open_cursor() does.
std::optional<SessionMeasures> measure_session(db::SessionStore& store, std::int64_t id,
                                               const Progress& progress = {});

// The measures as one JSON object: metrics.json's keys for `run`, and the rest by name
// (`verified` true when every hash matched).
nlohmann::json measures_json(const SessionMeasures& measures);

}  // namespace server
