#pragma once
// Debian's nats-server for the cluster tests: started on a free loopback port, stopped with the
// object, and started again on the same port (to test that the cluster resumes by itself).
#include <sys/types.h>

#include <cstdint>
#include <string>

namespace testing_support {

class NatsServer {
public:
    // With a token, clients must present it (nats-server --auth). Throws std::runtime_error when
    // nats-server does not start within 10 s.
    explicit NatsServer(std::string token = "");
    ~NatsServer();
    NatsServer(const NatsServer&) = delete;
    NatsServer& operator=(const NatsServer&) = delete;

    std::uint16_t port() const { return port_; }
    std::string url() const { return "nats://127.0.0.1:" + std::to_string(port_); }
    pid_t pid() const { return pid_; }  // for a test that stops it with SIGSTOP
    void stop();                        // SIGCONT and SIGTERM, and waits
    void start_again();                 // on the same port, after stop()
    // The server's log so far.
    std::string log() const;

private:
    void start(const std::string& port_argument);

    pid_t pid_ = -1;
    std::uint16_t port_ = 0;
    std::string log_path_;
    std::string token_;
};

}  // namespace testing_support
