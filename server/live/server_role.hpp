#pragma once
// What this server is, decided once at start by the composition root (HttpServer): a node, which
// runs missions (also a server outside any cluster), or an edge, which serves a cluster's
// clients and reaches the missions of its nodes over NATS. The transport asks the role what an
// upgrade becomes and the HTTP API's answers, and never asks which role it is. Included by the
// connection .cpp files and the two roles only (it brings Beast in).
#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "live/api_exchange.hpp"
#include "live/transport/connection_limits.hpp"
#include "live/transport/transport.hpp"

namespace server {

class Hub;

using UpgradeRequest = boost::beast::http::request<boost::beast::http::string_body>;

// What a Foxglove upgrade says in its URL (PROTOCOL.md "Foxglove").
struct FoxgloveAsk {
    std::string subprotocol;             // the one offered that the server answers with
    std::optional<std::string> mission;  // ?mission=ID; nullopt: the default mission
    std::optional<std::string> token;    // ?token=T; nullopt: an observer
    std::optional<std::string> node;     // ?node=NAME, on an edge where mission ids repeat
    std::string address;                 // the client's IP, for the token throttle
};

// The answer to a Foxglove upgrade: refused (`serve` empty) with an HTTP status and the reason
// for the body, or admitted, and `serve` takes the connection over.
struct FoxgloveAnswer {
    int status = 200;  // 404 no such mission, 403 not the operator token, 502/504 a node's fault
    std::string error;
    std::function<void(Transport, UpgradeRequest, ConnectionLimits::Hold)> serve;
};

class ServerRole {
public:
    virtual ~ServerRole() = default;

    // A native /ws upgrade that passed the Origin check: completes the handshake and serves it.
    virtual void serve_native(Transport transport, UpgradeRequest request, std::shared_ptr<Hub> hub,
                              ConnectionLimits::Hold hold) = 0;
    // Decides a Foxglove upgrade; `then` runs once, on any thread (an edge asks a node first).
    virtual void admit_foxglove(std::shared_ptr<Hub> hub, FoxgloveAsk ask,
                                std::function<void(FoxgloveAnswer)> then) = 0;

    // An answer that needs the work pool (the recorded sessions, a node's answer), nullopt when
    // the request is not one of those.
    virtual std::optional<ApiJob> answer_later(const ApiRequest& request, Hub& hub) = 0;
    // The rest of the API; nullopt when the target is not an API route (static files answer it).
    virtual std::optional<ApiReply> answer(const ApiRequest& request, Hub& hub) = 0;

    // An Origin allowed besides the server's own policy (an edge: the cluster's other edges, so
    // that a console served by one of them may move here).
    virtual bool allows_peer_origin(std::string_view origin) const = 0;
};

}  // namespace server
