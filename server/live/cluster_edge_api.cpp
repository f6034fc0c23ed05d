// An edge's HTTP API for sessions and missions: relayed to a node over NATS, the answer read back
// in parts (relayed_api.hpp).
#include "live/cluster_edge_impl.hpp"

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

}  // namespace server
