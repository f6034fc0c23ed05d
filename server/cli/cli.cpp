#include "cli/cli.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <functional>
#include <iostream>
#include <optional>
#include <string>

#include "cli/fuzzy_command.hpp"
#include "cli/lab_command.hpp"
#include "cli/run_command.hpp"
#include "cli/serve_command.hpp"
#include "cli/sessions_command.hpp"
#include "cli/study_command.hpp"
#include "live/build_id.hpp"

namespace server {
namespace {

std::string names_of(const std::vector<CLI::App*>& apps) {
    std::string names;
    for (const auto* sub : apps)
        names += (names.empty() ? "" : ", ") + sub->get_name();
    return names;
}

// After a parse error in a command that has subcommands (sessions) but got none: the word it
// took for one, or that one is missing, with the known ones named. nullopt for other errors.
std::optional<std::string> subcommand_problem(CLI::App& app) {
    CLI::App* deepest = &app;
    while (!deepest->get_subcommands().empty())
        deepest = deepest->get_subcommands().front();
    const auto known = deepest->get_subcommands({});
    if (deepest == &app || known.empty())
        return std::nullopt;
    const std::string command = "swarmpilot " + deepest->get_name();
    const auto extra = deepest->remaining();
    const std::string what = extra.empty() || extra.front().starts_with('-')
                                 ? command + " needs a subcommand"
                                 : command + ": unknown subcommand '" + extra.front() + "'";
    return what + "; the subcommands are " + names_of(known) + " (" + command + " --help)";
}

}  // namespace

int run_cli(int argc, char** argv) {
    CLI::App app{"swarmpilot: steer a robot swarm in real time, watch it, replay it"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string(build_id()));
    std::function<int()> run;
    add_serve_command(app, run);
    add_edge_command(app, run);
    add_run_command(app, run);
    add_fuzzy_command(app, run);
    add_lab_command(app, run);
    add_sessions_command(app, run);
    add_study_command(app, run);
    const auto commands = app.get_subcommands({});
    const bool is_known = argc > 1 && std::any_of(commands.begin(), commands.end(), [&](auto* c) {
                              return c->get_name() == argv[1];
                          });
    if (argc > 1 && argv[1][0] != '-' && !is_known) {
        std::cerr << "swarmpilot: unknown command '" << argv[1] << "'; the commands are "
                  << names_of(commands) << " (swarmpilot --help)\n";
        return static_cast<int>(CLI::ExitCodes::ExtrasError);
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const bool about_words = dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr ||
                                 dynamic_cast<const CLI::RequiredError*>(&e) != nullptr;
        if (const auto problem = about_words ? subcommand_problem(app) : std::nullopt) {
            std::cerr << *problem << "\n";
            return static_cast<int>(CLI::ExitCodes::ExtrasError);
        }
        return app.exit(e);
    }
    return run();
}

}  // namespace server
