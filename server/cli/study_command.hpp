#pragma once
// `swarmpilot study validate FILE`: reads a study protocol (studies/README.md) as the server
// will, names its first problem, or summarises it: conditions, blocks, the trials a participant
// flies and the first participants' orders.
#include <CLI/App.hpp>
#include <functional>

namespace server {

void add_study_command(CLI::App& app, std::function<int()>& run);

}  // namespace server
