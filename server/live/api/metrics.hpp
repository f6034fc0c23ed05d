#pragma once
// The server's counters, rendered for GET /metrics in the Prometheus text format (version 0.0.4).
// Everything is an atomic updated where it happens, so that reading never stops a tick.
#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "live/operator_access.hpp"
#include "proto/error.hpp"

namespace server {

// A cumulative histogram over fixed upper bounds (seconds), lock-free.
class Histogram {
public:
    explicit Histogram(std::vector<double> upper_bounds);
    void observe(double value);

    struct Snapshot {
        std::vector<double> upper_bounds;
        std::vector<std::uint64_t> cumulative;  // per bound, then +Inf last
        double sum = 0;
    };
    Snapshot snapshot() const;

private:
    std::vector<double> bounds_;
    std::vector<std::atomic<std::uint64_t>> counts_;  // per bucket, not cumulative; +Inf last
    std::atomic<std::uint64_t> sum_micros_{0};
};

// The tick duration buckets, 0.25 ms to 100 ms: fine around the 5 ms budget.
std::vector<double> tick_duration_buckets();

// The protocols a WebSocket on /ws may speak: the `protocol` label in /metrics.
enum class WireProtocol { native, foxglove };
inline constexpr std::size_t kWireProtocolCount = 2;
const char* protocol_name(WireProtocol protocol);  // "native", "foxglove"

// What is counted for each protocol alike.
struct ProtocolMetrics {
    std::atomic<std::uint64_t> frames_sent{0};  // a Foxglove tick's messages count as one frame
    std::atomic<std::uint64_t> frames_dropped{0};
    std::atomic<std::int64_t> observers{0}, operators{0};
    std::atomic<std::uint64_t> connections_accepted{0};
    std::atomic<std::uint64_t> closed_stalled{0}, closed_oversize{0}, closed_binary{0},
        closed_flooding{0}, closed_idle{0}, closed_handshake{0};
};

struct ServerMetrics {
    std::array<ProtocolMetrics, kWireProtocolCount> protocols{};
    ProtocolMetrics& of(WireProtocol p) { return protocols[static_cast<std::size_t>(p)]; }
    const ProtocolMetrics& of(WireProtocol p) const {
        return protocols[static_cast<std::size_t>(p)];
    }

    std::atomic<std::uint64_t> commands_accepted{0};
    std::array<std::atomic<std::uint64_t>, proto::kErrorCodeCount>
        rejected{};  // by proto::ErrorCode
    std::atomic<std::int64_t> replay_viewers{0}, unjoined{0};
    std::atomic<std::uint64_t> accept_errors{0};  // failed accept()s: out of descriptors, mostly
    std::atomic<std::uint64_t> refused_origin{0}, refused_full{0}, refused_token{0};
    // Wrong operator tokens by the way they came (operator_access.hpp's TokenVia).
    std::array<std::atomic<std::uint64_t>, kTokenViaCount> token_refused{};
    // Tokens refused unread, their address throttled (token_throttle.hpp), by the way they came.
    std::array<std::atomic<std::uint64_t>, kTokenViaCount> token_throttled{};
    std::atomic<std::uint64_t> refused_http_full{0}, refused_per_ip{0};  // answered 503
    std::atomic<std::int64_t> http_connections{0};                       // plain HTTP, not upgraded
    std::atomic<std::int64_t> queued_bytes{0};  // waiting in every connection's queue

    void count_rejection(proto::ErrorCode code) {
        rejected[static_cast<std::size_t>(code)].fetch_add(1, std::memory_order_relaxed);
    }
};

// One mission's view for the metrics page.
struct MissionMetrics {
    std::int64_t id = 0;
    std::uint64_t ticks = 0;
    std::uint64_t ticks_late = 0;
    bool has_pilot = false;
    Histogram::Snapshot tick_seconds;
};

// What the session recorder reports.
struct RecorderMetrics {
    std::uint64_t batches = 0, rows = 0, queued_rows = 0;
    std::uint64_t keyframes_written = 0, keyframes_deferred = 0;
    double max_commit_s = 0;
    std::uint64_t write_errors = 0, sessions_stopped = 0, rows_dropped = 0, sessions_pruned = 0;
    bool writing = true;
};

std::string render_metrics(const ServerMetrics& metrics,
                           const std::vector<MissionMetrics>& missions,
                           const RecorderMetrics& recorder);

// The process's resident memory in bytes (from /proc/self/statm), 0 when unknown.
std::uint64_t resident_memory_bytes();

}  // namespace server
