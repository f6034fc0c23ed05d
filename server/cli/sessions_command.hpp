#pragma once
// `swarmpilot sessions`: the recorded sessions (list, show, export, verify).
#include <CLI/App.hpp>
#include <functional>

namespace server {

void add_sessions_command(CLI::App& app, std::function<int()>& run);

}  // namespace server
