#include <csignal>

#include "cli/cli.hpp"

int main(int argc, char** argv) {
    // A file size limit (ulimit -f) must fail the write that crosses it, with EFBIG, so that the
    // recorder stops and the live mission goes on, rather than kill the process.
    std::signal(SIGXFSZ, SIG_IGN);
    return server::run_cli(argc, argv);
}
