#pragma once
// A native WebSocket client of a node (proto/PROTOCOL.md): hello, roles, messages to this
// server's missions and recordings (native_session.hpp). Included by node_role.cpp only.
#include <memory>

#include "live/hub.hpp"
#include "live/server_role.hpp"

namespace server {

// Takes over a connection whose upgrade request has passed the Origin check: completes the
// handshake and serves the client until it goes.
void serve_node_socket(Transport transport, UpgradeRequest request, std::shared_ptr<Hub> hub,
                       ConnectionLimits::Hold hold);

}  // namespace server
