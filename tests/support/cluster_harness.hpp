#pragma once
// A cluster of real processes for tests: Debian's nats-server on a free loopback port, a node
// (`serve --nats`, with the test token, on a fresh store) and two edges (`swarmpilot edge`), each
// stopped with the object. And the waits and reads those tests share.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "nats_server.hpp"
#include "server_process.hpp"

namespace testing_support {

// True once `ready` holds, polled every 50 ms; false after `timeout`.
bool within(std::chrono::milliseconds timeout, const std::function<bool()>& ready);

// GET /api/missions on `port`; an empty array when it does not answer 200.
nlohmann::json missions_of(std::uint16_t port);
// GET /api/edges on `port`; an empty array when it does not answer 200.
nlohmann::json edges_of(std::uint16_t port);

// `serve` options for a node of `nats`'s cluster on the store `db`, named `name`.
std::vector<std::string> node_args(const NatsServer& nats, const std::string& db,
                                   std::vector<std::string> extra = {},
                                   const std::string& name = "node-a");
// An edge named `name`, returned once it lists `missions` missions (discovery: the node announces
// every second); throws std::runtime_error with its output when it does not within 5 s.
std::unique_ptr<ServerProcess> start_edge(const NatsServer& nats, const std::string& name,
                                          std::size_t missions = 1,
                                          std::vector<std::string> extra = {});

// The tick in a state frame's header.
std::uint64_t tick_of(const std::string& frame);

struct Cluster {
    NatsServer nats;
    std::string db;
    std::unique_ptr<ServerProcess> node, edge1, edge2;
    Cluster();
};

}  // namespace testing_support
