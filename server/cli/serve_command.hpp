#pragma once
// `swarmpilot serve`, the real-time server (a cluster's node with --nats), and `swarmpilot edge`,
// which serves a cluster's missions to browsers without simulating (PROTOCOL.md "Cluster").
#include <CLI/App.hpp>
#include <functional>

namespace server {

// Adds the subcommand to `app`; `run` is set to the action to take when it is chosen.
void add_serve_command(CLI::App& app, std::function<int()>& run);
void add_edge_command(CLI::App& app, std::function<int()>& run);

}  // namespace server
