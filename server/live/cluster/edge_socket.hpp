#pragma once
// A native WebSocket client of an edge: its messages go to the node that owns its mission
// (cluster_edge.hpp), which answers as it would its own socket. Included by edge_role.cpp only.
#include <memory>

#include "live/hub.hpp"
#include "live/server_role.hpp"

namespace server {

class ClusterEdge;

// Takes over a connection whose upgrade request has passed the Origin check.
void serve_edge_socket(Transport transport, UpgradeRequest request, std::shared_ptr<Hub> hub,
                       ConnectionLimits::Hold hold, std::shared_ptr<ClusterEdge> edge);

}  // namespace server
