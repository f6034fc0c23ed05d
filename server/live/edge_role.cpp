#include "live/edge_role.hpp"

#include <nlohmann/json.hpp>

#include "live/api/api_routes.hpp"
#include "live/cluster/cluster_edge.hpp"
#include "live/cluster/edge_socket.hpp"
#include "live/foxglove/foxglove_connection.hpp"
#include "live/transport/request_target.hpp"

namespace server {
namespace {

class EdgeRole : public ServerRole {
public:
    explicit EdgeRole(std::shared_ptr<ClusterEdge> edge) : edge_(std::move(edge)) {}

    void serve_native(Transport transport, UpgradeRequest request, std::shared_ptr<Hub> hub,
                      ConnectionLimits::Hold hold) override {
        serve_edge_socket(std::move(transport), std::move(request), std::move(hub), std::move(hold),
                          edge_);
    }

    // The mission's node admits the client (asked over NATS, so on the work pool) and sends the
    // mission's scenario.
    void admit_foxglove(std::shared_ptr<Hub> hub, FoxgloveAsk ask,
                        std::function<void(FoxgloveAnswer)> then) override {
        proto::Hello hello;
        hello.node = ask.node;
        if (ask.mission) {
            hello.mission = parse_id(*ask.mission);
            if (!hello.mission)
                return then({404, "mission: no mission " + *ask.mission, {}});
        }
        auto& jobs = hub->jobs();
        jobs.post([edge = edge_, hub = std::move(hub), ask = std::move(ask), hello,
                   then = std::move(then)] {
            auto admission = edge->admit_foxglove(hello, ask.token);
            then(foxglove_answer(hub, ask.subprotocol, std::move(admission)));
        });
    }

    // A mission's scenario document and the recorded sessions live on the nodes: the edge asks
    // one. The sessions are read-only here as on a node.
    std::optional<ApiJob> answer_later(const ApiRequest& request, Hub&) override {
        const std::string path = path_of(request.target);
        const bool sessions = path == "/api/sessions" || path.starts_with("/api/sessions/");
        if (!request.is_read()) {
            if (sessions)
                return [] { return api_method_not_allowed("GET, HEAD"); };
            return std::nullopt;
        }
        if (sessions || path.starts_with("/api/missions/"))
            return [edge = edge_, request] { return edge->relay_api(request); };
        return std::nullopt;
    }

    std::optional<ApiReply> answer(const ApiRequest& request, Hub& hub) override {
        const std::string path = path_of(request.target);
        if (path == "/api/missions") {
            if (!request.is_read())
                return api_error(405, "an edge creates no mission; POST /api/missions to a node");
            return api_json(200, edge_->missions_json());
        }
        if (path == "/api/edges") {
            if (!request.is_read())
                return api_method_not_allowed("GET, HEAD");
            return api_json(200, edge_->edges_json());
        }
        return handle_api(request, hub);  // /healthz, /metrics and the refusals
    }

    bool allows_peer_origin(std::string_view origin) const override {
        return edge_->peer_origin(origin);
    }

private:
    std::shared_ptr<ClusterEdge> edge_;
};

}  // namespace

std::shared_ptr<ServerRole> make_edge_role(std::shared_ptr<ClusterEdge> edge) {
    return std::make_shared<EdgeRole>(std::move(edge));
}

}  // namespace server
