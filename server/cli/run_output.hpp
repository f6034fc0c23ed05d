#pragma once
// The files a headless run writes (ARCHITECTURE.md section 3) besides trajectories.csv
// (review/trajectory_csv.hpp): metrics.json, and the report files of `swarmpilot lab`.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "sim/headless_run.hpp"

namespace server {

// The report as the JSON object of metrics.json (state_hash as 16 hex digits, goal_tick null
// when the goal was not reached).
nlohmann::json metrics_json(const sim::RunReport& report);

// Hex text of a state hash, 16 digits.
std::string hash_hex(std::uint64_t hash);

// Writes text to `path` through a temporary file beside it and a rename, so that a reader sees the
// old file or the whole new one, never a part (throws naming the path on failure).
void write_text_file(const std::filesystem::path& path, const std::string& text);

}  // namespace server
