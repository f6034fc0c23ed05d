#pragma once
// The files a headless run writes (ARCHITECTURE.md section 3) besides trajectories.csv
// (review/trajectory_csv.hpp): metrics.json, and the report files of `swarmpilot lab`.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "sim/headless_run.hpp"
#include "sim/route_pilot.hpp"

namespace server {

// The report as the JSON object of metrics.json (state_hash as 16 hex digits, goal_tick null
// when the goal was not reached, robot_contacts_by_cause when contacts were explained).
nlohmann::json metrics_json(const sim::RunReport& report);

// The route pilot's decisions, one CSV row each (pilot.csv): tick, mode, the waypoint it headed
// for, the link distance and the main group's size, centroid and radius, the point it aimed the
// group at, how many robots it was looking after, and the command (zero where it sent none).
std::string pilot_csv(const sim::RoutePilot& pilot);

// contacts.csv: one row a robot contact that began (sim/contact_causes.hpp), without a newline.
std::string contacts_csv_header();
std::string contacts_csv_row(const sim::ContactRecord& contact);

// Hex text of a state hash, 16 digits.
std::string hash_hex(std::uint64_t hash);

// Writes text to `path` through a temporary file beside it and a rename, so that a reader sees the
// old file or the whole new one, never a part (throws naming the path on failure).
void write_text_file(const std::filesystem::path& path, const std::string& text);

}  // namespace server
