#pragma once
// `swarmpilot lab couzin`: the swarm model against Couzin et al. (2002). Their phase diagram over
// d_ro and d_ra, which reading of their combination reproduces its four landmark states, and their
// collective memory (d_ro raised and lowered again from the state each step leaves).
#include <filesystem>
#include <string>

#include "cli/lab_report.hpp"

namespace server {

// Writes couzin.csv/.svg, couzin_readings.csv and couzin_hysteresis.csv/.svg into `out`, prints
// the tables, returns its part of index.html.
std::string couzin_experiment(const LabArgs& args, const std::filesystem::path& out);

}  // namespace server
