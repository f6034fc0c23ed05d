#pragma once
// The swarmpilot server: the console's static files, the HTTP API and the WebSocket /ws on one
// port, the default mission ticking from the start. Beast and Asio stay in the .cpp files.
#include <cstdint>
#include <memory>

#include "live/server_options.hpp"

namespace server {

// The URL the console is served at: scheme (https with TLS), --host and `port`, ending in "/".
std::string console_url(const ServerOptions& options, std::uint16_t port);

class HttpServer {
public:
    // Binds, listens and starts the default mission (options.scenario). Throws std::runtime_error
    // naming the address when it cannot listen, sim::ScenarioError for a bad scenario.
    explicit HttpServer(ServerOptions options);
    ~HttpServer();
    HttpServer(const HttpServer&) = delete;
    HttpServer& operator=(const HttpServer&) = delete;

    std::uint16_t port() const;
    // Sessions that a crash had left open, marked "crashed" when this server opened the store.
    int sessions_marked_crashed() const;
    // Serves on options.io_threads threads until stop() or SIGINT/SIGTERM; then stops accepting,
    // closes every WebSocket with 1001 (waiting at most 3 s for them), stops the missions and
    // returns.
    void run();
    // Thread-safe.
    void stop();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace server
