#pragma once
// The role of an edge (`swarmpilot edge`): its clients' sockets and the API answers go through
// the cluster (cluster_edge.hpp) to the nodes that own the missions.
#include <memory>

#include "live/server_role.hpp"

namespace server {

class ClusterEdge;

std::shared_ptr<ServerRole> make_edge_role(std::shared_ptr<ClusterEdge> edge);

}  // namespace server
