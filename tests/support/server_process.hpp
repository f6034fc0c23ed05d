#pragma once
// Starts `swarmpilot serve` (or any subcommand) as a child process on an ephemeral loopback port
// and stops it when the object goes away. The binary's path comes from SWARMPILOT_BIN.
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace testing_support {

std::string swarmpilot_binary();

// Starts `args` (args[0] a path) as a child that the kernel kills when this process dies, however
// it dies (an ASan abort included), so that no server outlives its test. Its stdout and stderr
// go to `out_fd` (-1: this process's). Returns its pid, -1 when it cannot start. The kernel ties
// it to the calling thread, not the process: start it from a thread that outlives it (the test's).
pid_t spawn_tied_child(std::vector<std::string> args, int out_fd = -1);

class ServerProcess {
public:
    // Runs `swarmpilot serve --port 0 <extra>` and waits for it to print its console URL.
    explicit ServerProcess(std::vector<std::string> extra_args,
                           std::chrono::seconds startup_timeout = std::chrono::seconds(20));
    // The same with another subcommand that serves (`edge`).
    ServerProcess(const std::string& subcommand, std::vector<std::string> extra_args,
                  std::chrono::seconds startup_timeout);
    ~ServerProcess();
    ServerProcess(const ServerProcess&) = delete;
    ServerProcess& operator=(const ServerProcess&) = delete;

    std::uint16_t port() const { return port_; }
    pid_t pid() const { return pid_; }
    const std::string& output() const { return output_; }  // stdout and stderr, read so far
    // Sends `signal` and waits; returns the exit status as from waitpid (WIFEXITED etc.).
    int stop(int signal);

private:
    pid_t pid_ = -1;
    int stdout_fd_ = -1;
    std::uint16_t port_ = 0;
    std::string output_;
};

struct HttpReply {
    int status = 0;
    std::string headers;
    std::string body;
};

// A TCP connection to 127.0.0.1:port, as a file descriptor for the caller to close; throws
// std::runtime_error when it cannot connect.
int connect_loopback(std::uint16_t port);

// One blocking HTTP/1.1 request over loopback (Connection: close), raw bytes so that malformed
// requests can be sent too. `raw_request` is sent as it is.
HttpReply http_raw(std::uint16_t port, const std::string& raw_request);
HttpReply http_get(std::uint16_t port, const std::string& target);

}  // namespace testing_support

namespace testing_support {

struct CommandResult {
    int exit_code = -1;
    std::string output;  // stdout and stderr together
};

// Runs `swarmpilot <args>` through the shell (args are passed as written) and waits for it.
CommandResult run_swarmpilot(const std::string& args);
// The same behind `prefix`, a command that runs the rest (setpriv ... to run as another user).
CommandResult run_swarmpilot_as(const std::string& prefix, const std::string& args);

// A fresh empty folder in this process's scratch folder (scratch.hpp), named after `tag`.
std::string fresh_temp_dir(const std::string& tag);

// The whole file as a string ("" when it cannot be read).
std::string read_file(const std::string& path);

}  // namespace testing_support
