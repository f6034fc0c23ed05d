#pragma once
// `swarmpilot fuzzy`: the fuzzy controller as a filter, for tuning and for checking it against
// other fuzzy engines.
#include <CLI/App.hpp>
#include <functional>

namespace server {

void add_fuzzy_command(CLI::App& app, std::function<int()>& run);

}  // namespace server
