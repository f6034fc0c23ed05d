#pragma once
// A server that takes part in a cluster (`swarmpilot serve --nats URL`): it keeps simulating and
// recording as alone, and also puts its missions on NATS for edges (cluster_edge.hpp), which hold
// the browsers. Subjects and payloads are in PROTOCOL.md "Cluster"; in short:
//
//   swarmpilot.node.NODE.announce        every second: the node and its missions (discovery)
//   swarmpilot.node.NODE.bye             the node is stopping
//   swarmpilot.node.NODE.m.ID.frame      each tick's frame, once, the bytes every client gets
//   swarmpilot.node.NODE.m.ID.ctl        what the mission says to all (presence, events)
//   swarmpilot.node.NODE.edge.EDGE.in    "CLIENT TEXT": a message of an edge's client
//   swarmpilot.node.NODE.edge.EDGE.leave "CLIENT": that client has gone
//   swarmpilot.edge.EDGE.CLIENT.{joined,ctl,frame}   what is that client's alone
//   swarmpilot.edge.EDGE.alive           every second, from each edge
//
// Every edge client is a NativeSession here, exactly as a socket of this server would be: the
// token is checked here, never on an edge. Clients of an edge that has been silent for 5 s (while
// this node is connected) leave their missions. Asio and nats.h stay in the .cpp file.
#include <memory>
#include <string>

#include "live/hub.hpp"

namespace boost::asio {
class io_context;
}

namespace server {

class ClusterNode {
public:
    // Connects to NATS (in the background until it answers) and starts announcing. Throws
    // std::invalid_argument for a bad --nats URL or credentials.
    ClusterNode(boost::asio::io_context& io, std::shared_ptr<Hub> hub, const std::string& url,
                const std::string& name);
    ~ClusterNode();  // says bye, disconnects
    ClusterNode(const ClusterNode&) = delete;
    ClusterNode& operator=(const ClusterNode&) = delete;

    // Says bye and stops announcing; the edges drop this node's missions at once.
    void stop();
    // The link's state and counts for /metrics.
    std::string metrics_text() const;

private:
    struct Impl;
    std::shared_ptr<Impl> impl_;
};

}  // namespace server
