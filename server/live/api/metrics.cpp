#include "live/api/metrics.hpp"

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "live/api/prometheus_text.hpp"

namespace server {

Histogram::Histogram(std::vector<double> upper_bounds)
    : bounds_(std::move(upper_bounds)), counts_(bounds_.size() + 1) {}

void Histogram::observe(double value) {
    std::size_t bucket = 0;
    while (bucket < bounds_.size() && value > bounds_[bucket])
        ++bucket;
    counts_[bucket].fetch_add(1, std::memory_order_relaxed);
    const auto micros = static_cast<std::uint64_t>(std::llround(std::max(0.0, value) * 1e6));
    sum_micros_.fetch_add(micros, std::memory_order_relaxed);
}

Histogram::Snapshot Histogram::snapshot() const {
    Snapshot s;
    s.upper_bounds = bounds_;
    std::uint64_t running = 0;
    for (const auto& count : counts_) {
        running += count.load(std::memory_order_relaxed);
        s.cumulative.push_back(running);
    }
    s.sum = static_cast<double>(sum_micros_.load(std::memory_order_relaxed)) / 1e6;
    return s;
}

std::vector<double> tick_duration_buckets() {
    return {0.00025, 0.0005, 0.001, 0.002, 0.003, 0.004, 0.005,
            0.0075,  0.01,   0.015, 0.02,  0.033, 0.05,  0.1};
}

namespace {

using prometheus::family;
using prometheus::sample;
using prometheus::single;

void histogram(std::ostringstream& out, const std::string& labels, const Histogram::Snapshot& s) {
    const char* name = "swarmpilot_tick_duration_seconds";
    for (std::size_t i = 0; i < s.upper_bounds.size(); ++i) {
        out << name << "_bucket{" << labels << ",le=\"" << s.upper_bounds[i] << "\"} "
            << s.cumulative[i] << '\n';
    }
    out << name << "_bucket{" << labels << ",le=\"+Inf\"} " << s.cumulative.back() << '\n';
    out << name << "_sum{" << labels << "} " << s.sum << '\n';
    out << name << "_count{" << labels << "} " << s.cumulative.back() << '\n';
}

// A family with one sample per protocol, `value` reading it from that protocol's counters.
template <class Value>
void per_protocol(std::ostringstream& out, const char* name, const char* type, const char* help,
                  const ServerMetrics& m, Value value) {
    family(out, name, type, help);
    for (std::size_t i = 0; i < kWireProtocolCount; ++i) {
        out << name << "{protocol=\"" << protocol_name(static_cast<WireProtocol>(i)) << "\"} "
            << value(m.protocols[i]) << '\n';
    }
}

}  // namespace

const char* protocol_name(WireProtocol protocol) {
    return protocol == WireProtocol::foxglove ? "foxglove" : "native";
}

std::string render_metrics(const ServerMetrics& m, const std::vector<MissionMetrics>& missions,
                           const RecorderMetrics& r) {
    std::ostringstream out;
    out.precision(9);
    family(out, "swarmpilot_tick_duration_seconds", "histogram",
           "Time one tick takes: step, frame encoding and hand-off to every client.");
    for (const auto& mission : missions)
        histogram(out, "mission=\"" + std::to_string(mission.id) + "\"", mission.tick_seconds);
    family(out, "swarmpilot_ticks_total", "counter", "Ticks simulated.");
    for (const auto& mission : missions)
        out << "swarmpilot_ticks_total{mission=\"" << mission.id << "\"} " << mission.ticks << '\n';
    family(out, "swarmpilot_ticks_late_total", "counter",
           "Ticks that began more than one period after their scheduled time.");
    for (const auto& mission : missions) {
        out << "swarmpilot_ticks_late_total{mission=\"" << mission.id << "\"} "
            << mission.ticks_late << '\n';
    }
    per_protocol(out, "swarmpilot_frames_sent_total", "counter", "State frames written to clients.",
                 m, [](const ProtocolMetrics& p) { return p.frames_sent.load(); });
    per_protocol(out, "swarmpilot_frames_dropped_total", "counter",
                 "State frames replaced by a newer one before a slow client could take them.", m,
                 [](const ProtocolMetrics& p) { return p.frames_dropped.load(); });
    family(out, "swarmpilot_clients", "gauge", "WebSocket clients by role.");
    std::int64_t pilots = 0;
    for (const auto& mission : missions)
        pilots += mission.has_pilot ? 1 : 0;
    for (std::size_t i = 0; i < kWireProtocolCount; ++i) {
        const auto& p = m.protocols[i];
        const std::string label =
            std::string("protocol=\"") + protocol_name(static_cast<WireProtocol>(i)) + "\"";
        out << "swarmpilot_clients{" << label << ",role=\"observer\"} " << p.observers.load()
            << "\nswarmpilot_clients{" << label << ",role=\"operator\"} " << p.operators.load()
            << '\n';
    }
    out << "swarmpilot_clients{role=\"pilot\"} " << pilots << '\n'
        << "swarmpilot_clients{role=\"replay\"} " << m.replay_viewers.load() << '\n'
        << "swarmpilot_clients{role=\"none\"} " << m.unjoined.load() << '\n';
    single(out, "swarmpilot_commands_accepted_total", "counter", "Pilot commands accepted.",
           m.commands_accepted.load());
    family(out, "swarmpilot_messages_rejected_total", "counter",
           "Client messages answered with an error, by error code.");
    for (std::size_t code = 0; code < proto::kErrorCodeCount; ++code) {
        out << "swarmpilot_messages_rejected_total{reason=\""
            << proto::error_code_name(static_cast<proto::ErrorCode>(code)) << "\"} "
            << m.rejected[code].load() << '\n';
    }
    per_protocol(out, "swarmpilot_connections_total", "counter", "WebSocket connections accepted.",
                 m, [](const ProtocolMetrics& p) { return p.connections_accepted.load(); });
    single(out, "swarmpilot_accept_errors_total", "counter",
           "Failed accepts (out of file descriptors, mostly); the server retries after 100 ms.",
           m.accept_errors.load());
    family(out, "swarmpilot_connections_refused_total", "counter",
           "WebSocket upgrades refused, by reason.");
    out << "swarmpilot_connections_refused_total{reason=\"origin\"} " << m.refused_origin.load()
        << "\nswarmpilot_connections_refused_total{reason=\"full\"} " << m.refused_full.load()
        << "\nswarmpilot_connections_refused_total{reason=\"token\"} " << m.refused_token.load()
        << "\nswarmpilot_connections_refused_total{reason=\"http_full\"} "
        << m.refused_http_full.load()
        << "\nswarmpilot_connections_refused_total{reason=\"per_ip\"} " << m.refused_per_ip.load()
        << '\n';
    family(out, "swarmpilot_operator_token_refused_total", "counter",
           "Wrong or missing operator tokens, by the way they came (native hello, Foxglove "
           "upgrade, HTTP API).");
    for (std::size_t k = 0; k < m.token_refused.size(); ++k) {
        out << "swarmpilot_operator_token_refused_total{via=\""
            << token_via_name(static_cast<TokenVia>(k)) << "\"} " << m.token_refused[k].load()
            << '\n';
    }
    family(out, "swarmpilot_operator_token_throttled_total", "counter",
           "Operator tokens refused unread: their address had sent too many wrong ones of late.");
    for (std::size_t k = 0; k < m.token_throttled.size(); ++k) {
        out << "swarmpilot_operator_token_throttled_total{via=\""
            << token_via_name(static_cast<TokenVia>(k)) << "\"} " << m.token_throttled[k].load()
            << '\n';
    }
    single(out, "swarmpilot_http_connections", "gauge",
           "Plain HTTP connections open now (keep-alive included; upgraded WebSockets not).",
           m.http_connections.load());
    family(out, "swarmpilot_connections_closed_total", "counter",
           "WebSocket connections the server closed, by reason.");
    for (std::size_t i = 0; i < kWireProtocolCount; ++i) {
        const auto& p = m.protocols[i];
        const std::string prefix = std::string("swarmpilot_connections_closed_total{protocol=\"") +
                                   protocol_name(static_cast<WireProtocol>(i)) + "\",reason=\"";
        out << prefix << "stalled\"} " << p.closed_stalled.load() << '\n'
            << prefix << "too_big\"} " << p.closed_oversize.load() << '\n'
            << prefix << "binary\"} " << p.closed_binary.load() << '\n'
            << prefix << "flooding\"} " << p.closed_flooding.load() << '\n'
            << prefix << "idle\"} " << p.closed_idle.load() << '\n'
            << prefix << "handshake\"} " << p.closed_handshake.load() << '\n';
    }
    single(out, "swarmpilot_outbound_queued_bytes", "gauge",
           "Bytes waiting in the clients' send queues (frames and control messages).",
           m.queued_bytes.load());
    single(out, "swarmpilot_recorder_batches_total", "counter",
           "Transactions the recorder committed.", r.batches);
    single(out, "swarmpilot_recorder_rows_total", "counter", "Rows the recorder wrote.", r.rows);
    single(out, "swarmpilot_recorder_queued_rows", "gauge", "Rows waiting for the recorder.",
           r.queued_rows);
    single(out, "swarmpilot_recorder_keyframes_written_total", "counter", "Keyframes recorded.",
           r.keyframes_written);
    single(out, "swarmpilot_recorder_keyframes_deferred_total", "counter",
           "Keyframes put off because the disk was behind (offered again the next tick).",
           r.keyframes_deferred);
    single(out, "swarmpilot_recorder_commit_seconds_max", "gauge", "The longest commit so far.",
           r.max_commit_s);
    single(out, "swarmpilot_recorder_write_errors_total", "counter",
           "Batches that failed to write (disk full, file size limit, I/O) and were rolled back.",
           r.write_errors);
    single(out, "swarmpilot_recorder_sessions_stopped_total", "counter",
           "Sessions whose recording a failed write stopped (marked incomplete).",
           r.sessions_stopped);
    single(out, "swarmpilot_recorder_rows_dropped_total", "counter",
           "Rows not recorded because their session's recording had stopped.", r.rows_dropped);
    single(out, "swarmpilot_recorder_sessions_pruned_total", "counter",
           "Finished sessions deleted by --keep-sessions / --max-db-size.", r.sessions_pruned);
    single(out, "swarmpilot_recorder_writing", "gauge",
           "1 while the recorder's writes succeed, 0 from a failed write until the next success.",
           r.writing ? 1 : 0);
    single(out, "process_resident_memory_bytes", "gauge", "Resident memory size in bytes.",
           resident_memory_bytes());
    return out.str();
}

std::uint64_t resident_memory_bytes() {
    std::ifstream statm("/proc/self/statm");
    std::uint64_t size = 0, resident = 0;
    if (!(statm >> size >> resident))
        return 0;
    return resident * static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));
}

}  // namespace server
