#include "live/websocket_connection.hpp"

#include "live/cluster_edge.hpp"
#include "live/native_front.hpp"
#include "live/native_session.hpp"
#include "live/websocket_session.hpp"

namespace server {

namespace http = boost::beast::http;

namespace {

// A WebSocket of the native protocol (PROTOCOL.md): JSON text from the client, frames to it.
class NativeSocket : public WebSocketSession {
public:
    NativeSocket(Transport&& transport, std::shared_ptr<Hub> hub)
        : WebSocketSession(std::move(transport), std::move(hub), WireProtocol::native) {}

    // MissionClient: any thread.
    void send_control(SharedBytes message) override {
        post_to_strand([self = self(), m = std::move(message)] { self->queue_control(m); });
    }
    void send_frame(const LiveFrame& frame) override {
        post_to_strand([self = self(), f = frame.bytes] { self->queue_frame(f); });
    }
    void send_view_frame(const LiveFrame& frame, const proto::ViewRequest& view) override {
        post_to_strand(
            [self = self(), frame, view] { self->queue_frame(view_bytes(frame, view)); });
    }

protected:
    std::shared_ptr<NativeSocket> self() {
        return std::static_pointer_cast<NativeSocket>(shared_from_this());
    }
    bool accepts_binary() const override { return false; }
    bool needs_greeting() const override { return true; }  // the hello

    void count_role(proto::Role role) {
        count_as(role == proto::Role::replay      ? &hub().metrics().replay_viewers
                 : role == proto::Role::operator_ ? &wire().operators
                                                  : &wire().observers);
    }
};

// A client of this server's own missions and recordings.
class WebSocketConnection : public NativeSocket {
public:
    using NativeSocket::NativeSocket;

private:
    void on_open() override {
        native_ = std::make_unique<NativeSession>(
            hub(), id(), weak_from_this(), [this](SharedBytes message) { queue_control(message); },
            [this](proto::Role role) {
                count_role(role);
                greeted();
            },
            false);
    }

    void on_finish() override { native_.reset(); }

    void refuse(proto::ErrorCode code, const std::string& message) override {
        native_->refuse(code, message);
    }

    void on_message(std::string text, bool) override { native_->on_text(text); }

    std::unique_ptr<NativeSession> native_;
};

// A client of an edge: its messages go to the node that owns its mission, which answers as it
// would its own socket. The edge itself answers only what needs no node: a malformed message, a
// message before the hello, a ping, and a live client's view (applied here, to the frames this
// edge fans out).
class EdgeConnection : public NativeSocket {
public:
    using NativeSocket::NativeSocket;

private:
    ClusterEdge& edge() { return *hub().edge(); }

    void on_open() override {}
    void on_finish() override { edge().forget(id()); }

    void refuse(proto::ErrorCode code, const std::string& message) override {
        hub().metrics().count_rejection(code);
        queue_control(make_shared_bytes(proto::make_error_message(code, message, std::nullopt)));
    }

    void on_message(std::string text, bool) override {
        auto message = pre_dispatch(text, said_hello_, front_);
        if (!message)
            return;
        if (auto* view = std::get_if<proto::View>(&*message); view && live_)
            edge().set_view(id(), view->view);
        edge().forward(id(), text);
    }

    void on_hello(const proto::Hello& hello, std::string_view text) {
        auto route = edge().joined_route(id());
        std::string problem;
        if (!route)
            route = edge().route(hello, problem);
        if (!route) {
            hub().metrics().count_rejection(proto::ErrorCode::not_found);
            return queue_control(make_shared_bytes(problem));
        }
        if (!said_hello_) {
            count_role(hello.role);
            greeted();
            live_ = !hello.replay;
            said_hello_ = true;
        }
        edge().forward_hello(id(), *route, weak_from_this(), gone_callback(), text);
    }

    // The node has gone: what the client had from it is over.
    std::function<void(const std::string&)> gone_callback() {
        return [weak = weak_from_this()](const std::string& why) {
            auto session = weak.lock();
            if (!session)
                return;
            auto self = std::static_pointer_cast<EdgeConnection>(session);
            self->post_to_strand([self, why] {
                self->refuse(proto::ErrorCode::not_found, why + "; reconnect to continue");
                self->close_with(CloseCode::going_away);
            });
        };
    }

    bool said_hello_ = false;  // to a node; whether it accepted is the node's to say
    bool live_ = false;
    // What comes before forwarding: parse errors, the hello, ping.
    const NativeFront front_{
        [this](proto::ErrorCode code, const std::string& why, std::optional<std::int64_t> seq) {
            hub().metrics().count_rejection(code);
            queue_control(make_shared_bytes(proto::make_error_message(code, why, seq)));
        },
        [this](SharedBytes message) { queue_control(std::move(message)); },
        [this](const proto::Hello& hello, std::string_view text) { on_hello(hello, text); }};
};

}  // namespace

void serve_websocket(Transport transport, http::request<http::string_body> request,
                     std::shared_ptr<Hub> hub, ConnectionLimits::Hold hold) {
    std::shared_ptr<WebSocketSession> session;
    if (hub->edge())
        session = std::make_shared<EdgeConnection>(std::move(transport), std::move(hub));
    else
        session = std::make_shared<WebSocketConnection>(std::move(transport), std::move(hub));
    session->start(std::move(request), std::nullopt, std::move(hold));
}

}  // namespace server
