#pragma once
// A recorded session as an MCAP file (PROTOCOL.md "Foxglove", "MCAP export"): the topics of the
// live Foxglove socket (/swarm/robots every `every` ticks, /world, /swarm/metrics), the session's
// commands (/swarm/commands) and events (/swarm/events), and a Metadata record "swarmpilot"
// with the scenario, seed and builds. Log time is simulation time (tick x dt). Re-simulated
// with the replay cursor, so the robots are the recording's to the bit.
#include <cstdint>
#include <filesystem>
#include <string>

#include "db/session_store.hpp"
#include "review/session_review.hpp"

namespace server {

struct McapExport {
    int every = 1;         // ticks between /swarm/robots and /swarm/metrics messages, >= 1
    std::string exporter;  // the exporting build, for the Metadata record
};

// False when there is no such session. Throws std::runtime_error when the file cannot be
// written, sim::ScenarioError when the recorded scenario does not load.
bool export_session_mcap(db::SessionStore& store, std::int64_t id, const McapExport& options,
                         const std::filesystem::path& out, const Progress& progress = {});

}  // namespace server
