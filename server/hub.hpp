#pragma once
// What every connection of the server shares: the options, the counters, the Origin policy, the
// missions and the set of live WebSocket connections. One per server; it outlives them all.
#include <atomic>
#include <cstdint>

#include "connection_set.hpp"
#include "metrics.hpp"
#include "mission_registry.hpp"
#include "origin_policy.hpp"
#include "server_options.hpp"

namespace server {

struct Hub {
    Hub(boost::asio::io_context& io, ServerOptions o, std::uint16_t bound_port)
        : options(std::move(o)),
          origins(options.host, bound_port, options.allowed_origins),
          missions(io, metrics, options.max_missions, options.max_robots, options.sim_threads),
          connections(options.max_clients) {}

    std::int64_t new_client_id() { return next_client_id.fetch_add(1); }

    const ServerOptions options;
    ServerMetrics metrics;
    OriginPolicy origins;
    MissionRegistry missions;
    ConnectionSet connections;
    std::atomic<std::int64_t> next_client_id{1};
};

}  // namespace server
