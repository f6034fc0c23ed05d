#include "server_process.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include "scratch.hpp"

extern char** environ;

namespace testing_support {
namespace {

// The port in the server's "console: http://HOST:PORT/" line, once a whole line is there.
std::uint16_t announced_port(const std::string& output) {
    const auto at = output.find("console: http://");
    if (at == std::string::npos)
        return 0;
    const auto end = output.find('\n', at);
    if (end == std::string::npos)
        return 0;
    const auto colon = output.rfind(':', end);
    return static_cast<std::uint16_t>(std::atoi(output.c_str() + colon + 1));
}

}  // namespace

std::string swarmpilot_binary() {
    const char* bin = std::getenv("SWARMPILOT_BIN");
    if (!bin)
        throw std::runtime_error("SWARMPILOT_BIN is not set");
    return bin;
}

pid_t spawn_tied_child(std::vector<std::string> args, int out_fd) {
    std::vector<char*> argv;
    for (auto& a : args)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid != 0)
        return pid;
    // The child: only async-signal-safe calls until exec.
    if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent)
        _exit(127);  // the parent is gone already
    if (out_fd >= 0) {
        dup2(out_fd, STDOUT_FILENO);
        dup2(out_fd, STDERR_FILENO);
        close(out_fd);
    }
    execve(argv[0], argv.data(), environ);
    _exit(127);
}

ServerProcess::ServerProcess(std::vector<std::string> extra_args,
                             std::chrono::seconds startup_timeout)
    : ServerProcess("serve", std::move(extra_args), startup_timeout) {}

ServerProcess::ServerProcess(const std::string& subcommand, std::vector<std::string> extra_args,
                             std::chrono::seconds startup_timeout) {
    std::vector<std::string> args = {swarmpilot_binary(), subcommand, "--port", "0"};
    args.insert(args.end(), extra_args.begin(), extra_args.end());
    int pipe_fds[2];
    if (pipe2(pipe_fds, O_CLOEXEC) != 0)
        throw std::runtime_error("pipe failed");
    const std::string program = args[0];
    pid_ = spawn_tied_child(std::move(args), pipe_fds[1]);
    close(pipe_fds[1]);
    stdout_fd_ = pipe_fds[0];
    if (pid_ < 0)
        throw std::runtime_error("cannot start " + program);

    const auto deadline = std::chrono::steady_clock::now() + startup_timeout;
    while (!(port_ = announced_port(output_))) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
            deadline - std::chrono::steady_clock::now());
        pollfd pfd{stdout_fd_, POLLIN, 0};
        if (left.count() <= 0 || poll(&pfd, 1, static_cast<int>(left.count())) <= 0) {
            stop(SIGKILL);
            throw std::runtime_error("server did not start; output: " + output_);
        }
        char chunk[512];
        const ssize_t n = read(stdout_fd_, chunk, sizeof chunk);
        if (n <= 0) {
            stop(SIGKILL);
            throw std::runtime_error("server exited during start; output: " + output_);
        }
        output_.append(chunk, static_cast<std::size_t>(n));
    }
}

ServerProcess::~ServerProcess() {
    if (pid_ > 0)
        stop(SIGKILL);
    if (stdout_fd_ >= 0)
        close(stdout_fd_);
}

int ServerProcess::stop(int signal) {
    if (pid_ <= 0)
        return 0;
    kill(pid_, signal);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    char chunk[512];
    ssize_t n;
    while ((n = read(stdout_fd_, chunk, sizeof chunk)) > 0) {
        output_.append(chunk, static_cast<std::size_t>(n));
    }
    return status;
}

int connect_loopback(std::uint16_t port) {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(port);
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
        const int error = errno;
        close(fd);
        throw std::runtime_error("cannot connect to port " + std::to_string(port) + ": " +
                                 std::strerror(error));
    }
    return fd;
}

HttpReply http_raw(std::uint16_t port, const std::string& raw_request) {
    const int fd = connect_loopback(port);
    timeval patience{15, 0};  // a server that never answers fails the test instead of hanging it
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &patience, sizeof patience);
    std::size_t sent = 0;
    while (sent < raw_request.size()) {
        const ssize_t n =
            send(fd, raw_request.data() + sent, raw_request.size() - sent, MSG_NOSIGNAL);
        if (n <= 0)
            break;
        sent += static_cast<std::size_t>(n);
    }
    std::string reply;
    char chunk[4096];
    ssize_t n;
    while ((n = recv(fd, chunk, sizeof chunk, 0)) > 0)
        reply.append(chunk, static_cast<size_t>(n));
    close(fd);
    HttpReply out;
    const auto end_of_headers = reply.find("\r\n\r\n");
    if (reply.rfind("HTTP/1.1 ", 0) != 0 || end_of_headers == std::string::npos)
        return out;
    out.status = std::stoi(reply.substr(9, 3));
    out.headers = reply.substr(0, end_of_headers);
    out.body = reply.substr(end_of_headers + 4);
    return out;
}

HttpReply http_get(std::uint16_t port, const std::string& target) {
    return http_raw(port,
                    "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
}

}  // namespace testing_support

namespace testing_support {

CommandResult run_swarmpilot(const std::string& args) {
    return run_swarmpilot_as("", args);
}

CommandResult run_swarmpilot_as(const std::string& prefix, const std::string& args) {
    CommandResult result;
    const std::string command =
        (prefix.empty() ? "" : prefix + " ") + swarmpilot_binary() + " " + args + " 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe)
        return result;
    char chunk[4096];
    std::size_t n;
    while ((n = fread(chunk, 1, sizeof chunk, pipe)) > 0)
        result.output.append(chunk, n);
    const int status = pclose(pipe);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return result;
}

std::string fresh_temp_dir(const std::string& tag) {
    const auto dir = scratch_path(tag);
    std::filesystem::create_directories(dir);
    return dir.string();
}

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

}  // namespace testing_support
