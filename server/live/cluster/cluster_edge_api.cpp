// An edge's HTTP API for sessions and missions: relayed to a node over NATS, the answer read back
// in parts (relayed_api.hpp).
#include "live/cluster/cluster_edge_impl.hpp"

#include <filesystem>

namespace server {

ApiReply ClusterEdge::Impl::relay_api(const ApiRequest& request) {
    const auto target = RequestTarget::parse(request.target);
    std::optional<std::string> node = target ? target->query_value("node") : std::nullopt;
    if (!node)
        node = node_for(request.target);
    ApiReply reply;
    reply.status = 503;
    if (!node || cluster_name_problem(*node)) {
        reply.body = json{{"error", "no node of the cluster is known"}}.dump() + "\n";
        return reply;
    }
    RelayedReplyReader reader(std::filesystem::temp_directory_path());
    link.request_parts(subjects::api(*node), encode_relayed_request(request), 10000,
                       [&](std::string_view part) { return reader.add(part); });
    if (!reader.started()) {
        reply.status = 504;
        reply.body = json{{"error", "node " + *node + " did not answer within 10 s"}}.dump() + "\n";
        return reply;
    }
    return reader.finish();
}

// The node that answers a target without ?node=: a mission's own node, else the first node.
std::optional<std::string> ClusterEdge::Impl::node_for(const std::string& target) const {
    static constexpr std::string_view kMissions = "/api/missions/";
    std::lock_guard lock(mutex);
    if (target.starts_with(kMissions)) {
        const auto id = parse_id(path_of(target).substr(kMissions.size()));
        for (const auto& [name, node] : nodes) {
            for (const auto& mission : node.missions) {
                if (id && mission.value("id", std::int64_t{0}) == *id)
                    return name;
            }
        }
    }
    if (nodes.empty())
        return std::nullopt;
    return nodes.begin()->first;
}

json ClusterEdge::Impl::edges_json() const {
    std::lock_guard lock(mutex);
    std::map<std::string, std::pair<std::string, bool>> all;
    for (const auto& [edge, url] : peers)
        all[edge] = {url, false};
    if (!own_url.empty())
        all[id] = {own_url, true};
    json list = json::array();
    for (const auto& [edge, entry] : all)
        list.push_back({{"edge", edge}, {"url", entry.first}, {"self", entry.second}});
    return list;
}

json ClusterEdge::Impl::missions_json() const {
    std::lock_guard lock(mutex);
    json list = json::array();
    for (const auto& [name, node] : nodes) {
        for (json mission : node.missions) {
            mission["node"] = name;
            list.push_back(std::move(mission));
        }
    }
    return list;
}

std::string ClusterEdge::Impl::metrics_text() const {
    std::size_t node_count = 0, client_count = 0;
    std::uint64_t late = 0;
    {
        std::lock_guard lock(mutex);
        node_count = nodes.size();
        client_count = clients.size();
        late = frames_late;
    }
    std::ostringstream text;
    text << nats_metrics_text(link, "edge");
    prometheus::single(text, "swarmpilot_edge_nodes", "gauge",
                       "Nodes whose announcements this edge hears", node_count);
    prometheus::single(text, "swarmpilot_edge_routed_clients", "gauge", "Clients routed to a node",
                       client_count);
    prometheus::single(text, "swarmpilot_edge_frames_late_total", "counter",
                       "Frames dropped for arriving over a second later than the quickest "
                       "(a stall's backlog)",
                       late);
    return text.str();
}

}  // namespace server
