#pragma once
// The files a headless run writes (ARCHITECTURE.md section 3) besides trajectories.csv
// (review/trajectory_csv.hpp): metrics.json, and the report files of `swarmpilot lab`.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "review/output_file.hpp"
#include "review/run_metrics.hpp"
#include "sim/headless_run.hpp"
#include "sim/route_pilot.hpp"

namespace server {

// The route pilot's decisions, one CSV row each (pilot.csv): tick, mode, the waypoint it headed
// for, the link distance and the main group's size, centroid and radius, the point it aimed the
// group at, how many robots it was looking after, and the command (zero where it sent none).
std::string pilot_csv(const sim::RoutePilot& pilot);

// contacts.csv: one row a robot contact that began (sim/contact_causes.hpp), without a newline.
std::string contacts_csv_header();
std::string contacts_csv_row(const sim::ContactRecord& contact);

}  // namespace server
