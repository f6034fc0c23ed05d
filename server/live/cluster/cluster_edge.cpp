#include "live/cluster/cluster_edge.hpp"

#include "live/cluster/cluster_edge_impl.hpp"

namespace server {

ClusterEdge::ClusterEdge(asio::io_context& io, const std::string& url, const std::string& name)
    : impl_(std::make_shared<Impl>(io, url, name)) {
    impl_->start();
}

ClusterEdge::~ClusterEdge() {
    impl_->stop();
}

std::optional<EdgeRoute> ClusterEdge::route(const proto::Hello& hello, std::string& problem) const {
    return impl_->route(hello, problem);
}
std::optional<EdgeRoute> ClusterEdge::joined_route(std::int64_t client) const {
    return impl_->joined_route(client);
}
void ClusterEdge::forward_hello(std::int64_t client, const EdgeRoute& route,
                                std::weak_ptr<MissionClient> to,
                                std::function<void(const std::string&)> gone,
                                std::string_view hello) {
    impl_->forward_hello(client, route, std::move(to), std::move(gone), hello);
}
void ClusterEdge::forward(std::int64_t client, std::string_view text) {
    impl_->forward(client, text);
}
void ClusterEdge::forget(std::int64_t client) {
    impl_->forget(client);
}
void ClusterEdge::set_view(std::int64_t client, std::optional<proto::ViewRequest> view) {
    impl_->set_view(client, std::move(view));
}
FoxgloveAdmission ClusterEdge::admit_foxglove(const proto::Hello& hello,
                                              const std::optional<std::string>& token) {
    return impl_->admit_foxglove(hello, token);
}
ApiReply ClusterEdge::relay_api(const ApiRequest& request) {
    return impl_->relay_api(request);
}
nlohmann::json ClusterEdge::missions_json() const {
    return impl_->missions_json();
}
void ClusterEdge::advertise(std::string url) {
    impl_->advertise(std::move(url));
}
nlohmann::json ClusterEdge::edges_json() const {
    return impl_->edges_json();
}
bool ClusterEdge::peer_origin(std::string_view origin) const {
    return impl_->peer_origin(origin);
}
std::string ClusterEdge::metrics_text() const {
    return impl_->metrics_text();
}
const std::string& ClusterEdge::id() const {
    return impl_->id;
}
void ClusterEdge::stop() {
    impl_->stop();
}

std::optional<EdgeRoute> ClusterEdge::Impl::route(const proto::Hello& hello,
                                                  std::string& problem) const {
    std::lock_guard lock(mutex);
    if (nodes.empty()) {
        problem = error_text(proto::ErrorCode::not_found,
                             "hello: no node of the cluster has announced itself yet");
        return std::nullopt;
    }
    if (hello.node && !nodes.contains(*hello.node)) {
        problem = error_text(proto::ErrorCode::not_found,
                             "hello.node: no node " + *hello.node + " in the cluster");
        return std::nullopt;
    }
    const auto named = [&](const std::string& name) { return !hello.node || *hello.node == name; };
    if (hello.replay)
        return EdgeRoute{hello.node.value_or(nodes.begin()->first), 0};
    std::vector<EdgeRoute> found;
    for (const auto& [name, node] : nodes) {
        for (const auto& mission : node.missions) {
            const auto id = mission.value("id", std::int64_t{0});
            if (named(name) && (!hello.mission || id == *hello.mission))
                found.push_back({name, id});
        }
    }
    if (found.size() == 1 || (!found.empty() && !hello.mission))
        return found.front();
    if (found.empty()) {
        const std::string where = hello.node ? " on node " + *hello.node : "";
        problem = error_text(
            proto::ErrorCode::not_found,
            hello.mission ? "hello.mission: no mission " + std::to_string(*hello.mission) + where
                          : "hello: no mission runs" + where);
    } else {
        problem = error_text(proto::ErrorCode::bad_value,
                             "hello.mission: mission " + std::to_string(*hello.mission) +
                                 " runs on several nodes (" + found[0].node + ", " + found[1].node +
                                 "); name one in hello.node");
    }
    return std::nullopt;
}

}  // namespace server
