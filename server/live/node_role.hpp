#pragma once
// The role of a server that runs missions: a node of a cluster, or a server outside any.
#include <memory>
#include <string>

#include "live/server_role.hpp"

namespace server {

// `console_url`: where browsers reach this server, the one entry of its GET /api/edges (a console
// asks every server for the edges it may reconnect through; a node has none but itself).
std::shared_ptr<ServerRole> make_node_role(std::string console_url);

}  // namespace server
