#pragma once
// One HTTP connection: read a request, answer it (the API, else a console file), repeat while
// keep-alive; an upgrade to /ws hands the socket to a WebSocket connection. Included by the
// listener only.
#include <boost/asio/ip/tcp.hpp>
#include <memory>

#include "live/hub.hpp"

namespace server {

// Serves `socket` until the client goes or the request timeout passes.
void serve_http(boost::asio::ip::tcp::socket socket, std::shared_ptr<Hub> hub);

}  // namespace server
