#include "cli/fuzzy_command.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "sim/scenario.hpp"

namespace server {
namespace {

int run_fuzzy(const std::string& scenario_name) {
    sim::FuzzyDef def = sim::default_fuzzy();
    if (!scenario_name.empty()) {
        try {
            def = sim::load_scenario(scenario_name).fuzzy;
        } catch (const std::exception& e) {
            std::cerr << "swarmpilot fuzzy: " << e.what() << "\n";
            return 1;
        }
    }
    const sim::FuzzyController controller(def);
    int status = 0;
    std::string line;
    for (std::size_t number = 1; std::getline(std::cin, line); ++number) {
        if (line.find_first_not_of(" \t\r") == std::string::npos)
            continue;
        std::istringstream in(line);
        double distance = NAN, separation = NAN;
        std::string rest;
        if (!(in >> distance >> separation) || (in >> rest) || !(distance >= 0 && distance <= 1) ||
            !(separation >= 0 && separation <= 1)) {
            std::cerr << "swarmpilot fuzzy: line " << number
                      << ": expected two numbers in [0, 1]: distance separation\n";
            status = 1;
            continue;
        }
        const double integrity = controller.integrity(distance, separation);
        std::printf("%.12g %.12g\n", integrity, def.mu_max * integrity);
    }
    return status;
}

}  // namespace

void add_fuzzy_command(CLI::App& app, std::function<int()>& run) {
    auto scenario = std::make_shared<std::string>();
    auto* cmd = app.add_subcommand(
        "fuzzy",
        "Read 'distance separation' lines (normalised by r_ZOA, 0..1) on stdin, print "
        "'integrity mu' per line");
    cmd->add_option("--scenario", *scenario,
                    "Take the controller from this scenario (default: the shipped rule base)");
    cmd->callback([&run, scenario] { run = [scenario] { return run_fuzzy(*scenario); }; });
}

}  // namespace server
