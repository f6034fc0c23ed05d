#include "live/hub.hpp"

#include <iostream>

#include "db/study_store.hpp"
#include "live/server_role.hpp"
#include "live/transport/tls_context.hpp"

namespace server {
namespace {

db::RecorderOptions recorder_options(const ServerOptions& server) {
    db::RecorderOptions options;
    options.retention = {server.keep_sessions, server.max_db_bytes};
    options.on_pruned = [](const std::vector<std::int64_t>& deleted) {
        std::cerr << "swarmpilot: retention deleted " << deleted.size() << " session(s), "
                  << deleted.front()
                  << (deleted.size() > 1 ? " to " + std::to_string(deleted.back()) : "")
                  << " (--keep-sessions, --max-db-size)\n";
    };
    options.on_failure = [](const db::RecordingFailure& failure) {
        std::cerr << "swarmpilot: recording of session " << failure.session
                  << " stopped (incomplete, last stored tick " << failure.last_stored_tick
                  << "): " << failure.error << "; the mission goes on unrecorded\n";
    };
    return options;
}

// Trials that were in flight when the server last stopped are over: their participants fly them
// again from the start (studies/README.md).
void interrupt_study_trials(const std::string& db_path) {
    db::Database database(db_path);
    const int interrupted = db::StudyStore(database).interrupt_flying();
    if (interrupted > 0) {
        std::cerr << "swarmpilot: " << interrupted
                  << " study trial(s) were in flight when the server stopped: marked "
                     "interrupted, to be flown again from their start\n";
    }
}

}  // namespace

bool Hub::allows_origin(std::string_view origin) const {
    return origins_.allows(origin) || (role_ && role_->allows_peer_origin(origin));
}

Hub::Hub(boost::asio::io_context& io, ServerOptions options, std::uint16_t bound_port)
    : options_(std::move(options)),
      tls_(options_.tls_cert.empty() ? nullptr
                                     : make_tls_context(options_.tls_cert, options_.tls_key)),
      origins_(options_.host, bound_port, options_.allowed_origins,
               options_.tls_cert.empty() ? "http" : "https"),
      recorder_(options_.edge
                    ? nullptr
                    : std::make_unique<db::Recorder>(options_.db_path, recorder_options(options_))),
      missions_(io, metrics_, recorder_.get(), options_),
      connections_(options_.max_clients),
      limits_(options_.max_http_connections, options_.max_per_ip, metrics_.http_connections),
      jobs_(options_.work_threads) {
    if (recorder_)
        interrupt_study_trials(options_.db_path);
}

void Hub::begin_shutdown() {
    missions_.stop_all();
    connections_.close_all();
}

void Hub::finish_shutdown() {
    jobs_.stop_and_join();
    // The io and job threads have stopped: nothing else touches the missions now.
    for (const auto& mission : missions_.all())
        mission->end_recording();
}

}  // namespace server
