#pragma once
// One WebSocket client on /ws (proto/PROTOCOL.md): hello, roles, messages to its mission, and a
// send queue with one write in flight (see outbound_queue.hpp). Included by http_connection.cpp
// only.
#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>

#include <memory>

#include "live/hub.hpp"
#include "live/transport.hpp"

namespace server {

// Takes over a connection whose upgrade request has passed the Origin check: completes the
// handshake and serves the client until it goes.
void serve_websocket(Transport transport,
                     boost::beast::http::request<boost::beast::http::string_body> request,
                     std::shared_ptr<Hub> hub, ConnectionLimits::Hold hold);

}  // namespace server
