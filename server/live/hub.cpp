#include "live/hub.hpp"

namespace server {

Hub::Hub(boost::asio::io_context& io, ServerOptions options, std::uint16_t bound_port)
    : options_(std::move(options)),
      origins_(options_.host, bound_port, options_.allowed_origins),
      recorder_(options_.db_path),
      missions_(io, metrics_, recorder_, options_),
      connections_(options_.max_clients),
      jobs_(options_.work_threads) {}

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
