#pragma once
// What the connections of one server share, and all that a connection may do with it: read the
// options, count in the metrics, check an Origin, join and leave the set of live WebSockets, find
// and create missions, hand slow work to the background jobs. One per server; the connections
// hold it by shared_ptr, so it outlives the last of them. The owner (HttpServer) shuts it down.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "db/recorder.hpp"
#include "live/api/metrics.hpp"
#include "live/background_jobs.hpp"
#include "live/missions/mission_registry.hpp"
#include "live/missions/trial_flights.hpp"
#include "live/server_options.hpp"
#include "live/token_throttle.hpp"
#include "live/transport/connection_limits.hpp"
#include "live/transport/connection_set.hpp"
#include "live/transport/origin_policy.hpp"

namespace boost::asio::ssl {
class context;
}

namespace server {

class ServerRole;

class Hub {
public:
    Hub(boost::asio::io_context& io, ServerOptions options, std::uint16_t bound_port);
    Hub(const Hub&) = delete;
    Hub& operator=(const Hub&) = delete;

    // --- for connections (all thread-safe) ---
    const ServerOptions& options() const { return options_; }
    ServerMetrics& metrics() { return metrics_; }
    // The Origin policy, and the origins the role allows besides (an edge: those the cluster's
    // other edges advertise, so that a console served by one of them moves here).
    bool allows_origin(std::string_view origin) const;
    std::int64_t new_client_id() { return next_client_id_.fetch_add(1); }
    // False when the server is full (--max-clients) or shutting down: the caller closes.
    bool add_websocket(std::int64_t client, std::weak_ptr<Closable> connection) {
        return connections_.add(client, std::move(connection));
    }
    void remove_websocket(std::int64_t client) { connections_.remove(client); }
    MissionRegistry& missions() { return missions_; }
    TrialFlights& trial_flights() { return trial_flights_; }
    BackgroundJobs& jobs() { return jobs_; }
    // Who has been guessing the operator token (operator_access.hpp asks it).
    TokenThrottle& token_throttle() { return token_throttle_; }
    ConnectionLimits& limits() { return limits_; }
    // The TLS settings when the server speaks TLS (--tls-cert), else null.
    boost::asio::ssl::context* tls() const { return tls_.get(); }
    db::RecorderStats recorder_stats() const {
        return recorder_ ? recorder_->stats() : db::RecorderStats{};
    }
    // A node or an edge (server_role.hpp): what an upgrade becomes and who answers the API.
    ServerRole& role() const { return *role_; }
    // Lines for /metrics about the cluster link ("" outside a cluster).
    std::string cluster_metrics() const { return cluster_metrics_ ? cluster_metrics_() : ""; }

    // --- for the owner, before serving ---
    void set_role(std::shared_ptr<ServerRole> role) { role_ = std::move(role); }
    void set_cluster_metrics(std::function<std::string()> lines) {
        cluster_metrics_ = std::move(lines);
    }

    // --- for the owner ---
    // Stops every mission and asks every WebSocket to close (1001); adds none after.
    void begin_shutdown();
    std::size_t open_connections() const { return connections_.size(); }
    // Once the io threads have stopped: ends the background jobs and the recorded sessions.
    void finish_shutdown();

private:
    const ServerOptions options_;
    std::shared_ptr<boost::asio::ssl::context> tls_;
    ServerMetrics metrics_;
    OriginPolicy origins_;
    std::unique_ptr<db::Recorder> recorder_;  // null on an edge, which has no store
    MissionRegistry missions_;
    TrialFlights trial_flights_;
    std::shared_ptr<ServerRole> role_;
    std::function<std::string()> cluster_metrics_;
    ConnectionSet connections_;
    ConnectionLimits limits_;
    BackgroundJobs jobs_;
    TokenThrottle token_throttle_;
    std::atomic<std::int64_t> next_client_id_{1};
};

}  // namespace server
