#include "live/websocket_connection.hpp"

#include "db/session_store.hpp"
#include "live/operator_token.hpp"
#include "live/replay_viewer.hpp"
#include "live/wall_clock.hpp"
#include "live/websocket_session.hpp"
#include "proto/view_frame.hpp"

namespace server {

namespace http = boost::beast::http;

namespace {

// The native protocol (PROTOCOL.md): hello, roles, JSON messages to the mission, binary frames.
class WebSocketConnection : public WebSocketSession {
public:
    WebSocketConnection(Transport&& transport, std::shared_ptr<Hub> hub)
        : WebSocketSession(std::move(transport), std::move(hub), WireProtocol::native) {}

    // MissionClient: any thread.
    void send_control(SharedBytes message) override {
        post_to_strand([self = self(), m = std::move(message)] { self->queue_control(m); });
    }
    void send_frame(const LiveFrame& frame) override {
        post_to_strand([self = self(), f = frame.bytes] { self->queue_frame(f); });
    }
    void send_view_frame(const LiveFrame& frame, const proto::ViewRequest& view) override {
        post_to_strand([self = self(), frame, view] {
            auto bytes = proto::encode_view_of(*frame.state, view);
            self->queue_frame(bytes ? make_shared_bytes(std::move(*bytes)) : frame.bytes);
        });
    }

private:
    std::shared_ptr<WebSocketConnection> self() {
        return std::static_pointer_cast<WebSocketConnection>(shared_from_this());
    }

    void on_open() override {}
    bool accepts_binary() const override { return false; }
    bool needs_greeting() const override { return true; }  // the hello

    void on_finish() override {
        if (mission_)
            mission_->leave(id());
        replay_.reset();
    }

    void refuse(proto::ErrorCode code, const std::string& message) override {
        refuse(code, message, std::nullopt);
    }

    void refuse(proto::ErrorCode code, const std::string& message,
                std::optional<std::int64_t> ref_seq) {
        hub().metrics().count_rejection(code);
        queue_control(make_shared_bytes(proto::make_error_message(code, message, ref_seq)));
    }

    void on_message(std::string text, bool) override {
        auto parsed = proto::parse_client_message(text);
        if (auto* error = std::get_if<proto::ParseError>(&parsed))
            return refuse(error->code, error->message, error->ref_seq);
        auto& message = std::get<proto::ClientMessage>(parsed);
        if (auto* hello = std::get_if<proto::Hello>(&message))
            return on_hello(*hello);
        if (!mission_ && !replay_)
            return refuse(proto::ErrorCode::forbidden, "send hello first");
        if (auto* ping = std::get_if<proto::Ping>(&message)) {
            return queue_control(make_shared_bytes(proto::make_pong(ping->t, unix_now())));
        }
        if (auto* control = std::get_if<proto::ReplayControl>(&message)) {
            if (!replay_) {
                return refuse(proto::ErrorCode::forbidden,
                              "replay: this connection watches a live mission, not a recording");
            }
            return replay_->control(*control);
        }
        if (auto* focus = std::get_if<proto::Focus>(&message); focus && replay_)
            return replay_->focus(*focus);
        if (auto* view = std::get_if<proto::View>(&message); view && replay_)
            return replay_->view(*view);
        if (replay_) {
            return refuse(
                proto::ErrorCode::forbidden,
                "this connection watches a recording; only replay, focus, view and ping apply");
        }
        mission_->receive(id(), std::move(message));
    }

    void on_hello(const proto::Hello& hello) {
        if (mission_ || replay_)
            return refuse(proto::ErrorCode::bad_value, "hello: already sent on this connection");
        if (hello.replay)
            return open_replay(*hello.replay);
        if (hello.role == proto::Role::operator_ &&
            !tokens_equal(hello.token.value_or(""), hub().options().operator_token)) {
            return refuse(proto::ErrorCode::forbidden, "hello.token: not the operator token");
        }
        auto mission = hello.mission ? hub().missions().find(*hello.mission)
                                     : hub().missions().default_mission();
        if (!mission) {
            return refuse(proto::ErrorCode::not_found,
                          "hello.mission: no mission " + std::to_string(hello.mission.value_or(0)));
        }
        const bool operator_role = hello.role == proto::Role::operator_;
        const std::string name = hello.name.value_or(
            std::string(operator_role ? "operator " : "observer ") + std::to_string(id()));
        count_as(operator_role ? &wire().operators : &wire().observers);
        greeted();
        mission_ = std::move(mission);
        mission_->join(
            {id(), name, hello.role, weak_from_this(), std::nullopt, std::nullopt, false});
    }

    void open_replay(std::int64_t session) {
        bool exists = false;
        try {
            exists = db::SessionStore(hub().options().db_path).find(session).has_value();
        } catch (const std::exception&) {
            exists = false;  // an unreadable store has no session to show
        }
        if (!exists) {
            return refuse(proto::ErrorCode::not_found,
                          "hello.replay: no recorded session " + std::to_string(session));
        }
        count_as(&hub().metrics().replay_viewers);
        greeted();
        replay_ = std::make_unique<ReplayViewer>(hub().jobs(), hub().options().db_path, session,
                                                 id(), weak_from_this());
    }

    std::shared_ptr<Mission> mission_;
    std::unique_ptr<ReplayViewer> replay_;
};

}  // namespace

void serve_websocket(Transport transport, http::request<http::string_body> request,
                     std::shared_ptr<Hub> hub, ConnectionLimits::Hold hold) {
    std::make_shared<WebSocketConnection>(std::move(transport), std::move(hub))
        ->start(std::move(request), std::nullopt, std::move(hold));
}

}  // namespace server
