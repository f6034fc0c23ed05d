#pragma once
// A run's metrics as metrics.json writes them (`swarmpilot run`, and a recorded session's
// measures, review/session_measures.hpp).
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "sim/headless_run.hpp"

namespace server {

// The report as the JSON object of metrics.json (state_hash as 16 hex digits, goal_tick null
// when the goal was not reached, robot_contacts_by_cause when contacts were explained).
nlohmann::json metrics_json(const sim::RunReport& report);

// Hex text of a state hash, 16 digits.
std::string hash_hex(std::uint64_t hash);

}  // namespace server
