#pragma once
// One HTTP connection: read a request, answer it (the API, else a console file), repeat while
// keep-alive; an upgrade to /ws hands the socket to a WebSocket connection. Included by the
// listener only.
#include <boost/asio/ip/tcp.hpp>
#include <memory>

#include "live/hub.hpp"

namespace server {

// Serves `socket` until the client goes or the request timeout passes; `hold` is its place in
// the connection limits, handed on to the WebSocket when it upgrades.
void serve_http(boost::asio::ip::tcp::socket socket, std::shared_ptr<Hub> hub,
                ConnectionLimits::Hold hold);

// Answers a connection over the limits with 503 and closes it, holding it at most a second.
void refuse_http(boost::asio::ip::tcp::socket socket, ConnectionLimits::Refusal why);

}  // namespace server
