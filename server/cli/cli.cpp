#include "cli/cli.hpp"

#include <CLI/CLI.hpp>
#include <functional>

#include "cli/fuzzy_command.hpp"
#include "cli/lab_command.hpp"
#include "cli/run_command.hpp"
#include "cli/serve_command.hpp"
#include "cli/sessions_command.hpp"
#include "live/build_id.hpp"

namespace server {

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
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    return run();
}

}  // namespace server
