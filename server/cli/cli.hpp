#pragma once
// The `swarmpilot` command line (ARCHITECTURE.md section 3): one executable, one subcommand per
// job.

namespace server {

// Parses argv, runs the chosen subcommand, returns the process exit code.
int run_cli(int argc, char** argv);

}  // namespace server
