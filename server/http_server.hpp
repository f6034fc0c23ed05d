#pragma once
// The swarmpilot server: HTTP (static console files, health) on one port. Beast stays in the .cpp.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

namespace server {

struct ServerOptions {
    std::string host = "127.0.0.1";  // loopback unless told otherwise
    std::uint16_t port = 8080;       // 0 picks a free port; port() tells which
    std::filesystem::path web_dir;   // the console's files
    std::size_t max_header_bytes = 8 * 1024;
    std::size_t max_body_bytes = 64 * 1024;
    int request_timeout_s = 15;  // a request must arrive whole within this
};

class HttpServer {
public:
    // Binds and listens; throws std::runtime_error naming the address when it cannot.
    explicit HttpServer(ServerOptions options);
    ~HttpServer();
    HttpServer(const HttpServer&) = delete;
    HttpServer& operator=(const HttpServer&) = delete;

    std::uint16_t port() const;
    // Serves until stop() or SIGINT/SIGTERM; returns after every connection is closed.
    void run();
    // Thread-safe.
    void stop();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace server
