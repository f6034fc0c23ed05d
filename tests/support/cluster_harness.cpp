#include "cluster_harness.hpp"

#include <stdexcept>
#include <thread>

#include "live_server.hpp"

namespace testing_support {

using namespace std::chrono_literals;
using nlohmann::json;

bool within(std::chrono::milliseconds timeout, const std::function<bool()>& ready) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!ready()) {
        if (std::chrono::steady_clock::now() > deadline)
            return false;
        std::this_thread::sleep_for(50ms);
    }
    return true;
}

json missions_of(std::uint16_t port) {
    const auto reply = http_get(port, "/api/missions");
    return reply.status == 200 ? json::parse(reply.body) : json::array();
}

json edges_of(std::uint16_t port) {
    const auto reply = http_get(port, "/api/edges");
    return reply.status == 200 ? json::parse(reply.body) : json::array();
}

std::vector<std::string> node_args(const NatsServer& nats, const std::string& db,
                                   std::vector<std::string> extra, const std::string& name) {
    std::vector<std::string> args = {"--db",   db,         "--operator-token", kTestToken,
                                     "--nats", nats.url(), "--node-name",      name};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
}

std::unique_ptr<ServerProcess> start_edge(const NatsServer& nats, const std::string& name,
                                          std::size_t missions, std::vector<std::string> extra) {
    std::vector<std::string> args = {"--nats", nats.url(), "--edge-name", name};
    args.insert(args.end(), extra.begin(), extra.end());
    auto edge = std::make_unique<ServerProcess>("edge", args, 20s);
    if (!within(5s, [&] { return missions_of(edge->port()).size() == missions; })) {
        throw std::runtime_error("edge " + name + " did not list " + std::to_string(missions) +
                                 " mission(s) within 5 s: " + edge->output());
    }
    return edge;
}

std::uint64_t tick_of(const std::string& frame) {
    return decode(frame).tick;
}

Cluster::Cluster()
    : db(fresh_temp_dir("cluster") + "/node.db"),
      node(std::make_unique<ServerProcess>(node_args(nats, db))),
      edge1(start_edge(nats, "edge-one")),
      edge2(start_edge(nats, "edge-two")) {}

}  // namespace testing_support
