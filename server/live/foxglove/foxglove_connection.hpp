#pragma once
// One Foxglove WebSocket client on /ws (PROTOCOL.md "Foxglove"): a connection whose upgrade
// offered the subprotocol foxglove.websocket.v1 (or foxglove.sdk.v1). It joins a mission like a
// native client, as an observer or, with the operator token, as an operator that may publish
// commands on /swarm/command; the mission is this server's or, on an edge, a node's
// (foxglove_mission.hpp). Included by the two roles only (node_role.cpp, edge_role.cpp).
#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>
#include <memory>
#include <string>

#include "live/foxglove/foxglove_mission.hpp"
#include "live/hub.hpp"
#include "live/server_role.hpp"
#include "live/transport/transport.hpp"

namespace server {

struct FoxgloveSetup {
    std::string subprotocol;  // the one offered that the server answers with
    std::shared_ptr<FoxgloveMission> mission;
    bool operator_role = false;  // the request carried the operator token
};

// Takes over a connection whose upgrade request has passed the Origin and token checks.
void serve_foxglove(Transport transport,
                    boost::beast::http::request<boost::beast::http::string_body> request,
                    std::shared_ptr<Hub> hub, FoxgloveSetup setup, ConnectionLimits::Hold hold);

// What a role answers a Foxglove upgrade once `admission` is decided: the refusal, or serving the
// client with the mission admitted.
FoxgloveAnswer foxglove_answer(std::shared_ptr<Hub> hub, const std::string& subprotocol,
                               FoxgloveAdmission admission);

}  // namespace server
