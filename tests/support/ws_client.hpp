#pragma once
// A WebSocket client for tests (Boost.Beast), driven by the calling thread: every wait has a
// timeout, so a test fails rather than hangs when the server does not answer.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace testing_support {

struct WsMessage {
    bool binary = false;
    std::string data;
};

struct WsOptions {
    std::string origin;             // the Origin header; "" sends none
    int receive_buffer = 0;         // SO_RCVBUF in bytes before connecting; 0 leaves the default
    std::string target = "/ws";     // path and query of the upgrade request
    std::string subprotocols = "";  // Sec-WebSocket-Protocol offered ("a, b"); "" offers none
};

class WsClient {
public:
    // Connects to ws://127.0.0.1:PORT/ws (or options.target); throws std::runtime_error when the
    // handshake fails.
    explicit WsClient(std::uint16_t port, WsOptions options = {});
    ~WsClient();
    WsClient(const WsClient&) = delete;
    WsClient& operator=(const WsClient&) = delete;

    void send_text(const std::string& text);
    void send_binary(const std::string& bytes);

    // The next message, or nullopt when none came within `timeout` or the connection closed.
    std::optional<WsMessage> read(std::chrono::milliseconds timeout = std::chrono::seconds(5));
    // Reads until a message `wanted` accepts, dropping the others; nullopt on timeout or close.
    std::optional<WsMessage> read_until(const std::function<bool(const WsMessage&)>& wanted,
                                        std::chrono::milliseconds timeout);
    // Reads (skipping frames and other types) until a JSON message of `type`; throws on timeout.
    nlohmann::json read_type(const std::string& type,
                             std::chrono::milliseconds timeout = std::chrono::seconds(5));
    // Reads until a state frame; throws on timeout.
    std::string read_frame(std::chrono::milliseconds timeout = std::chrono::seconds(5));

    // Once the server closed the connection: its close code (1000, 1009, ...); nullopt before.
    std::optional<int> close_code() const;
    std::string close_reason() const;  // the close frame's reason text ("" before or without one)
    bool is_open() const;
    // The subprotocol the server chose ("" when none).
    const std::string& subprotocol() const;
    void close();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// The HTTP status with which the server answers an upgrade to /ws (101 when it accepts).
int websocket_upgrade_status(std::uint16_t port, const std::string& origin,
                             const std::string& key = "dGhlIHNhbXBsZSBub25jZQ==");

}  // namespace testing_support
