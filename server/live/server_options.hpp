#pragma once
// Everything `swarmpilot serve` can be told, with the defaults a first run gets.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace server {

// Connections over the limits being answered 503 at once (each for at most a second). Room for a
// burst of 1,000 beyond --max-http-connections to be told when to retry; one beyond this is closed
// without an answer, so that refusing never takes many descriptors itself.
constexpr std::size_t kMaxRefusingAtOnce = 1024;

struct ServerOptions {
    std::string host = "127.0.0.1";         // loopback unless told otherwise
    std::uint16_t port = 8080;              // 0 picks a free port
    std::filesystem::path web_dir;          // the console's files
    std::string scenario = "zigzag";        // the default mission's scenario: a name or a path
    std::string db_path = "swarmpilot.db";  // the session store (migrated before the server starts)
    std::string operator_token;             // 16..128 URL-safe characters (see operator_token.hpp)
    std::vector<std::string> allowed_origins;  // beyond loopback and the server's own origin
    // TLS on the same port (https:// and wss://, TLS 1.2+) when both are set: PEM files.
    std::string tls_cert, tls_key;
    // Retention: the newest N sessions kept (0: all), and a cap on the store's data in bytes (0:
    // none); the oldest finished sessions go first, a live one never.
    std::optional<std::int64_t> keep_sessions;  // the newest N kept; nullopt: all
    std::uint64_t max_db_bytes = 0;

    // Cluster (PROTOCOL.md "Cluster"): the NATS server(s), this member's name (a node's must be
    // unique in the cluster), and whether this is an edge (no simulation, no store).
    std::string nats_url;  // "" outside a cluster
    std::string cluster_name;
    bool edge = false;
    // The URL browsers reach an edge at, told to the other edges for consoles that lose theirs
    // ("": the console URL, unless the edge listens on every address).
    std::string advertise_url;

    int io_threads = 2;    // threads serving sockets and ticking missions, 1 .. 64
    int sim_threads = 1;   // threads for each mission's simulation step, 1 .. 64
    int work_threads = 1;  // threads for replays, series and exports, 1 .. 64

    // HTTP
    std::size_t max_header_bytes = 8 * 1024;
    std::size_t max_body_bytes = 64 * 1024;
    int request_timeout_s = 15;  // a request must arrive whole within this
    // Plain HTTP connections at once (keep-alive ones too); more are answered 503 at once.
    std::size_t max_http_connections = 256;
    // Connections of any kind from one client address; more are answered 503 at once. Generous:
    // a classroom behind one NAT address shares it.
    std::size_t max_per_ip = 1024;

    // WebSocket
    // More get close 1013 with "retry after 5 s". Room for a burst of 1,000 observers at once.
    std::size_t max_clients = 2048;
    // The kernel's send buffer per connection. Fixed rather than autotuned (up to 4 MiB), so that
    // a stalled client shows as stalled within a few frames and holds little memory.
    int send_buffer_bytes = 256 * 1024;
    std::size_t max_message_bytes = 64 * 1024;  // a larger message closes with 1009
    int handshake_timeout_s = 10;
    int idle_timeout_s = 60;      // no data (not even a pong to our ping) for this long: closed
    double stall_timeout_s = 10;  // a write in flight longer than this: closed
    std::size_t max_control_backlog = 1024;  // unsent control messages; more: closed as stalled
    double message_rate = 50;                // client messages a second on average, per connection
    double message_burst = 100;

    // Missions
    int keyframe_every_ticks = 150;  // a full state in the recording this often (5 s at 30 Hz)
    std::size_t max_missions = 8;
    int max_robots = 20000;  // per mission created over the API
};

}  // namespace server
