#pragma once
// `swarmpilot serve`: the real-time server.
#include <CLI/App.hpp>
#include <functional>

namespace server {

// Adds the subcommand to `app`; `run` is set to the action to take when it is chosen.
void add_serve_command(CLI::App& app, std::function<int()>& run);

}  // namespace server
