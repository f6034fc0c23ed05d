#include "nats_server.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <thread>
#include <vector>

#include "server_process.hpp"

namespace testing_support {

NatsServer::NatsServer(std::string token) : token_(std::move(token)) {
    start("-1");  // nats-server picks a free port and says which
}

NatsServer::~NatsServer() {
    stop();
}

void NatsServer::start(const std::string& port_argument) {
    if (log_path_.empty())
        log_path_ = fresh_temp_dir("nats") + "/nats-server.log";
    // A log file rather than a pipe: nobody reads a pipe after the start, and a full one would
    // stall the server.
    std::vector<std::string> args = {"/usr/sbin/nats-server", "-a", "127.0.0.1", "-p",
                                     port_argument,           "-l", log_path_};
    if (!token_.empty()) {
        args.push_back("--auth");
        args.push_back(token_);
    }
    const std::size_t from = read_file(log_path_).size();
    if (!std::filesystem::exists(args[0]) || (pid_ = spawn_tied_child(std::move(args))) < 0)
        throw std::runtime_error("cannot start /usr/sbin/nats-server (package nats-server)");
    // "... Listening for client connections on 127.0.0.1:PORT", then "... Server is ready".
    const std::string listening = "Listening for client connections on 127.0.0.1:";
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    std::string fresh;
    while (true) {
        const std::string whole = read_file(log_path_);
        fresh = whole.substr(std::min(from, whole.size()));
        if (fresh.find("Server is ready") != std::string::npos &&
            fresh.find(listening) != std::string::npos)
            break;
        if (std::chrono::steady_clock::now() > deadline) {
            stop();
            throw std::runtime_error("nats-server did not start: " + fresh);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    port_ = static_cast<std::uint16_t>(
        std::stoi(fresh.substr(fresh.find(listening) + listening.size())));
}

void NatsServer::stop() {
    if (pid_ <= 0)
        return;
    kill(pid_, SIGCONT);  // a stopped server would not see the SIGTERM
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
}

std::string NatsServer::log() const {
    return read_file(log_path_);
}

void NatsServer::start_again() {
    start(std::to_string(port_));
}

}  // namespace testing_support
