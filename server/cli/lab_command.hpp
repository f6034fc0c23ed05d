#pragma once
// `swarmpilot lab`: the paper's experiments (Fig. 5, 6, 7) and Couzin et al.'s collective
// states, rerun from seeds into CSV, SVG figures, tables and one index.html.
#include <CLI/App.hpp>
#include <functional>

namespace server {

void add_lab_command(CLI::App& app, std::function<int()>& run);

}  // namespace server
