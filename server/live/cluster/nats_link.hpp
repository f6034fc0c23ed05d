#pragma once
// One connection to a NATS server (the C client, libnats), for the cluster: a node publishes its
// missions on it and an edge serves them. The client reconnects by itself, forever, every 250 ms,
// and restores the subscriptions; it also connects in the background when the server is not up at
// start. Credentials come from the environment only (never a URL or the command line):
// SWARMPILOT_NATS_TOKEN, or SWARMPILOT_NATS_USER with SWARMPILOT_NATS_PASSWORD, or
// SWARMPILOT_NATS_CREDS (a .creds file). Thread-safe; nats.h stays in the .cpp file.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace server {

// What the link has moved since it was made.
struct NatsCounts {
    std::uint64_t messages_in = 0, bytes_in = 0, messages_out = 0, bytes_out = 0, reconnects = 0;
};

class NatsLink {
public:
    // A message: its subject, its payload and the subject to answer on ("" when none).
    using Handler = std::function<void(std::string_view subject, std::string_view data,
                                       std::string_view reply)>;

    // Prepares a connection to `url` (nats://HOST:PORT, or a comma-separated list) as `name`;
    // `on_connected` runs on every connection and reconnection, on a thread of the client's.
    // Throws std::invalid_argument naming the problem for a URL with credentials in it, a
    // malformed one or incomplete credentials, std::runtime_error when the client cannot be set
    // up.
    NatsLink(const std::string& url, const std::string& name, std::function<void()> on_connected);
    // Closes the connection; no handler runs after it returns. Never call it from a handler.
    ~NatsLink();
    NatsLink(const NatsLink&) = delete;
    NatsLink& operator=(const NatsLink&) = delete;

    // Connects now, or in the background when the server does not answer yet.
    void start();
    // After start(). Handlers of one subscription run one at a time, in the order the messages
    // came, on a thread of the subscription's own. Subscriptions last as long as the link.
    void subscribe(const std::string& subject, Handler handler);
    // Queues a message for the link's sending thread (outbox.hpp) and returns at once, even when
    // the NATS server takes nothing: false when it was dropped (the 8 MiB queue is full).
    bool publish(const std::string& subject, std::string_view data,
                 const std::string& reply = std::string());
    // As publish, for a frame: it replaces a frame of its subject not sent yet (latest frame
    // wins); false, and dropped, while the link is down.
    bool publish_latest(const std::string& subject, std::string_view data);
    // Sends now on the calling thread, in order with nothing else, and may block while the
    // server does not read: for a background job's answers (an export's parts), which must not
    // be dropped. False when the client refused the message (not connected, buffer full).
    bool publish_now(const std::string& subject, std::string_view data,
                     const std::string& reply = std::string());
    // Sends a request whose answer comes in one or more messages and hands each to `part`, in
    // order, until it returns false; false when a message did not come within `timeout_ms` of
    // the request or of the one before, or when the link dropped meanwhile (NATS delivers at most
    // once: a part may be missing, so none after the drop is handed on). Blocks: call it from a
    // background job, never from a socket thread or a handler.
    bool request_parts(const std::string& subject, std::string_view data, int timeout_ms,
                       const std::function<bool(std::string_view)>& part);
    bool connected() const;
    // How many times the connection was lost so far: a change says messages may be missing.
    std::uint64_t disconnections() const;
    NatsCounts counts() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Prometheus lines about `link`: swarmpilot_nats_connected and the counts of messages and bytes
// in and out, labelled with the member's role ("node" or "edge").
std::string nats_metrics_text(const NatsLink& link, std::string_view role);

// The problem with a cluster member's name (a node's or an edge's), or none: 1-64 characters of
// [A-Za-z0-9_-], since it is one token of a NATS subject.
std::optional<std::string> cluster_name_problem(std::string_view name);

// Why `url` cannot be an edge's advertised address (edge --advertise), nullopt when it can: an
// http:// or https:// URL of at most 256 printable characters, ending in "/", with a host and
// no credentials, query or fragment.
std::optional<std::string> advertised_url_problem(std::string_view url);

}  // namespace server
