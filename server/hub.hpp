#pragma once
// What every connection of the server shares: the options, the counters, the Origin policy, the
// session recorder, the missions, the set of live WebSocket connections and the work pool. One
// per server; it outlives them all.
#include <atomic>
#include <cstdint>

#include "connection_set.hpp"
#include "db/recorder.hpp"
#include "metrics.hpp"
#include "mission_registry.hpp"
#include "origin_policy.hpp"
#include "server_options.hpp"
#include "work_pool.hpp"

namespace server {

struct Hub {
    Hub(boost::asio::io_context& io, ServerOptions o, std::uint16_t bound_port)
        : options(std::move(o)),
          origins(options.host, bound_port, options.allowed_origins),
          recorder(options.db_path),
          missions(io, metrics, recorder, options),
          connections(options.max_clients),
          work(options.work_threads) {}

    std::int64_t new_client_id() { return next_client_id.fetch_add(1); }

    const ServerOptions options;
    ServerMetrics metrics;
    OriginPolicy origins;
    db::Recorder recorder;
    MissionRegistry missions;
    ConnectionSet connections;
    WorkPool work;
    std::atomic<std::int64_t> next_client_id{1};
};

}  // namespace server
