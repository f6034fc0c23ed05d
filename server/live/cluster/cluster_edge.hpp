#pragma once
// An edge of the cluster (`swarmpilot edge --nats URL`): no simulation and no database. It learns
// the nodes' missions from their announcements, carries its WebSocket clients' messages to the
// node that owns their mission and fans that mission's frames, received once over NATS, out to
// them (the edge socket, edge_socket.cpp). The node decides everything a message means;
// the edge only routes, applies a client's view to the frames, and tells clients when their node
// has gone (stopped, or silent for 3 s while the edge is connected). Edges tell each other the URL
// browsers reach them at, so that a console can move to another edge when its own goes away.
// Subjects: cluster_subjects.hpp. Thread-safe; Asio and nats.h stay in the .cpp file.
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "live/api_exchange.hpp"
#include "live/foxglove/foxglove_mission.hpp"
#include "live/missions/mission.hpp"
#include "proto/messages.hpp"

namespace boost::asio {
class io_context;
}

namespace server {

// Where a hello goes: a node, and the mission there (0 for a replay of one of its sessions).
struct EdgeRoute {
    std::string node;
    std::int64_t mission = 0;
};

class ClusterEdge {
public:
    // `name` identifies the edge in the node's logs; a random suffix makes each run distinct.
    // Throws std::invalid_argument for a bad --nats URL or credentials.
    ClusterEdge(boost::asio::io_context& io, const std::string& url, const std::string& name);
    ~ClusterEdge();
    ClusterEdge(const ClusterEdge&) = delete;
    ClusterEdge& operator=(const ClusterEdge&) = delete;

    // The node and mission a hello names: its mission (unique across the nodes), or the first
    // node's first mission; for a replay the first node. nullopt with `problem` set (an error
    // message for the client) when there is none.
    std::optional<EdgeRoute> route(const proto::Hello& hello, std::string& problem) const;
    // The route of a client whose hello a node has accepted, else nullopt: its later hellos go
    // there too (and are refused there, as on a node's own socket).
    std::optional<EdgeRoute> joined_route(std::int64_t client) const;
    // Sends a client's `hello` to the route's node. What the node answers goes to `to`; `gone`
    // (any thread) runs when that node has gone (stopped, restarted or silent), with the reason,
    // and nothing more comes.
    void forward_hello(std::int64_t client, const EdgeRoute& route, std::weak_ptr<MissionClient> to,
                       std::function<void(const std::string&)> gone, std::string_view hello);
    // Sends a later message of the client to the node its hello went to; nothing when the
    // client has no node (none yet, or it has gone).
    void forward(std::int64_t client, std::string_view text);
    // The client has gone: its node is told and nothing more is sent to it.
    void forget(std::int64_t client);
    // The view a live client wants of its frames (nullopt: all of them).
    void set_view(std::int64_t client, std::optional<proto::ViewRequest> view);

    // Whether a Foxglove client may join the mission `hello` names (its `mission` and `node`),
    // with `token` for the operator role: asked of that node within 10 s (else 504), and with
    // the mission's scenario, for the client's /world. Blocks: for the work pool.
    FoxgloveAdmission admit_foxglove(const proto::Hello& hello,
                                     const std::optional<std::string>& token);
    // A /api/sessions... or /api/missions/ID request, answered by the node in the target's
    // ?node= (default: the mission's node, else the first node) within 10 s, else 504. Blocks:
    // for the work pool.
    ApiReply relay_api(const ApiRequest& request);
    // GET /api/missions on an edge: every announced mission, with its node.
    nlohmann::json missions_json() const;
    // The URL browsers reach this edge at ("" for none), told to the other edges every second.
    void advertise(std::string url);
    // GET /api/edges: this edge and every other one heard within 3 s that advertises a URL, as
    // [{"edge": ID, "url": URL, "self": bool}] by edge id.
    nlohmann::json edges_json() const;
    // Whether `origin` (an Origin header) is that of a URL another edge advertised in this run
    // (also one that has gone since: its pages are open still).
    bool peer_origin(std::string_view origin) const;
    std::string metrics_text() const;
    const std::string& id() const;
    void stop();  // no more routing; every client is told its node has gone

private:
    struct Impl;
    std::shared_ptr<Impl> impl_;
};

}  // namespace server
