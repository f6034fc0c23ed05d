#pragma once
// `swarmpilot lab comms`: the route-piloted manoeuvres of Fig. 5 and Fig. 6 (zigzag and
// two_obstacles) over a radio that fails as radios do (sim/radio_link.hpp), where the paper's
// Fig. 6 only switches links off: success, time and path deviation as functions of packet loss
// (alone and in bursts of the same mean), of latency, and of a limited range with and without
// relaying.
#include <filesystem>
#include <string>

#include "cli/lab_report.hpp"

namespace server {

// Writes comms.csv and comms.svg into `out`, prints its tables, returns its part of index.html.
std::string comms_experiment(const LabArgs& args, const std::filesystem::path& out);

}  // namespace server
