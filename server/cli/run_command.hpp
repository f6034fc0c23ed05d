#pragma once
// `swarmpilot run`: one scenario, headless and faster than real time.
#include <CLI/App.hpp>
#include <functional>

namespace server {

void add_run_command(CLI::App& app, std::function<int()>& run);

}  // namespace server
