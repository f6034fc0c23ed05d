#pragma once
// The role of a server that runs missions: a node of a cluster, or a server outside any.
#include <memory>

#include "live/server_role.hpp"

namespace server {

std::shared_ptr<ServerRole> make_node_role();

}  // namespace server
