#include "live/websocket_connection.hpp"

#include <boost/asio/bind_executor.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>

#include "db/session_store.hpp"
#include "live/operator_token.hpp"
#include "live/rate_limiter.hpp"
#include "live/replay_viewer.hpp"
#include "live/wall_clock.hpp"
#include "proto/view_frame.hpp"

namespace server {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kRefusalBurst = 250;  // rate-limited messages tolerated at once

class WebSocketConnection : public MissionClient,
                            public Closable,
                            public std::enable_shared_from_this<WebSocketConnection> {
public:
    WebSocketConnection(tcp::socket&& socket, std::shared_ptr<Hub> hub)
        : ws_(std::move(socket)),
          hub_(std::move(hub)),
          id_(hub_->new_client_id()),
          rate_(hub_->options().message_rate, hub_->options().message_burst),
          refusals_(hub_->options().message_rate, kRefusalBurst) {}

    ~WebSocketConnection() override {
        hub_->metrics().queued_bytes.fetch_sub(static_cast<std::int64_t>(reported_queued_bytes_));
    }

    void run(http::request<http::string_body> request) {
        using namespace std::chrono;
        beast::get_lowest_layer(ws_).expires_never();  // the websocket's own timeouts take over
        ws_.set_option(websocket::stream_base::timeout{
            seconds(hub_->options().handshake_timeout_s), seconds(hub_->options().idle_timeout_s),
            true});  // keep-alive pings: a quiet but healthy client answers them
        ws_.set_option(websocket::stream_base::decorator(
            [](websocket::response_type& r) { r.set(http::field::server, "swarmpilot"); }));
        ws_.read_message_max(hub_->options().max_message_bytes);
        admitted_ = hub_->admit(id_, weak_from_this());
        ws_.async_accept(request, beast::bind_front_handler(&WebSocketConnection::on_accept,
                                                            shared_from_this()));
    }

    // MissionClient and Closable: any thread.
    void send_control(SharedBytes message) override {
        asio::post(ws_.get_executor(),
                   [self = shared_from_this(), m = std::move(message)] { self->queue_control(m); });
    }
    void send_frame(SharedBytes frame) override {
        asio::post(ws_.get_executor(),
                   [self = shared_from_this(), f = std::move(frame)] { self->queue_frame(f); });
    }
    void send_view_frame(std::shared_ptr<const proto::StateFrame> frame, SharedBytes whole,
                         const proto::ViewRequest& view) override {
        asio::post(ws_.get_executor(), [self = shared_from_this(), frame = std::move(frame),
                                        whole = std::move(whole), view] {
            auto bytes = proto::encode_view_of(*frame, view);
            self->queue_frame(bytes ? make_shared_bytes(std::move(*bytes)) : whole);
        });
    }
    void shut_down() override {
        asio::post(ws_.get_executor(), [self = shared_from_this()] {
            self->close_with(websocket::close_code::going_away);
        });
    }

private:
    // --- lifecycle ---------------------------------------------------------------------------

    void on_accept(beast::error_code ec) {
        if (ec)
            return finish();
        accepted_ = true;
        if (!admitted_) {
            hub_->metrics().refused_full.fetch_add(1);
            return close_with(websocket::close_code::try_again_later);
        }
        hub_->metrics().connections_accepted.fetch_add(1);
        role_gauge_ = &hub_->metrics().unjoined;
        role_gauge_->fetch_add(1);
        read();
    }

    // Runs once, when the read loop ends: every other path closes the socket or the websocket,
    // which ends the read with an error.
    void finish() {
        if (admitted_)
            hub_->forget(id_);
        if (mission_)
            mission_->leave(id_);
        replay_.reset();
        if (role_gauge_)
            role_gauge_->fetch_sub(1);
        role_gauge_ = nullptr;
        closing_ = true;
    }

    void close_with(websocket::close_code code) {
        if (closing_)
            return;
        closing_ = true;
        if (!accepted_) {
            beast::get_lowest_layer(ws_).close();
            return;
        }
        if (writing_) {
            close_after_write_ = code;  // one write at a time, and the close frame is a write
            return;
        }
        start_close(code);
    }

    void start_close(websocket::close_code code) {
        ws_.async_close(code, [self = shared_from_this()](beast::error_code) {
            // The read loop sees the close and finishes the connection.
        });
    }

    // A client that cannot keep up: no close frame can get through its full buffers, so the
    // socket is closed under it; its pending read and write end with an error.
    void drop_stalled() {
        hub_->metrics().closed_stalled.fetch_add(1);
        closing_ = true;
        beast::error_code ignored;
        beast::get_lowest_layer(ws_).socket().close(ignored);
    }

    // --- reading -----------------------------------------------------------------------------

    void read() {
        ws_.async_read(
            buffer_, beast::bind_front_handler(&WebSocketConnection::on_read, shared_from_this()));
    }

    void on_read(beast::error_code ec, std::size_t) {
        if (ec) {
            if (ec == websocket::error::message_too_big)
                hub_->metrics().closed_oversize.fetch_add(1);  // Beast closes with 1009
            if (ec == beast::error::timeout)
                hub_->metrics().closed_idle.fetch_add(1);  // not even a pong within --idle-timeout
            return finish();
        }
        if (!ws_.got_text()) {
            hub_->metrics().closed_binary.fetch_add(1);
            buffer_.consume(buffer_.size());
            close_with(websocket::close_code::unknown_data);
            return read();  // to see the close through
        }
        const std::string text = beast::buffers_to_string(buffer_.data());
        buffer_.consume(buffer_.size());
        if (!closing_)
            handle(text);
        read();
    }

    void refuse(proto::ErrorCode code, const std::string& message,
                std::optional<std::int64_t> ref_seq = std::nullopt) {
        hub_->metrics().count_rejection(code);
        queue_control(make_shared_bytes(proto::make_error_message(code, message, ref_seq)));
    }

    void handle(const std::string& text) {
        if (!rate_.allow(Clock::now())) {
            // Refusals have a bucket of their own (the rate, bursts of kRefusalBurst): a client
            // that goes on sending at more than twice the rate after being told is closed (1008)
            // rather than answered forever.
            if (!refusals_.allow(Clock::now())) {
                hub_->metrics().closed_flooding.fetch_add(1);
                return close_with(websocket::close_code::policy_error);
            }
            return refuse(proto::ErrorCode::rate_limited,
                          "more than " +
                              std::to_string(static_cast<int>(hub_->options().message_rate)) +
                              " messages a second; this one was dropped");
        }
        if (text.size() > proto::kMaxTextMessageBytes) {
            return refuse(proto::ErrorCode::too_large,
                          "message: " + std::to_string(text.size()) + " bytes, over the limit of " +
                              std::to_string(proto::kMaxTextMessageBytes));
        }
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
        mission_->receive(id_, std::move(message));
    }

    void on_hello(const proto::Hello& hello) {
        if (mission_ || replay_)
            return refuse(proto::ErrorCode::bad_value, "hello: already sent on this connection");
        if (hello.replay)
            return open_replay(*hello.replay);
        if (hello.role == proto::Role::operator_ &&
            !tokens_equal(hello.token.value_or(""), hub_->options().operator_token)) {
            return refuse(proto::ErrorCode::forbidden, "hello.token: not the operator token");
        }
        auto mission = hello.mission ? hub_->missions().find(*hello.mission)
                                     : hub_->missions().default_mission();
        if (!mission) {
            return refuse(proto::ErrorCode::not_found,
                          "hello.mission: no mission " + std::to_string(hello.mission.value_or(0)));
        }
        const bool operator_role = hello.role == proto::Role::operator_;
        const std::string name = hello.name.value_or(
            std::string(operator_role ? "operator " : "observer ") + std::to_string(id_));
        role_gauge_->fetch_sub(1);
        role_gauge_ = operator_role ? &hub_->metrics().operators : &hub_->metrics().observers;
        role_gauge_->fetch_add(1);
        mission_ = std::move(mission);
        mission_->join({id_, name, hello.role, weak_from_this(), std::nullopt, std::nullopt});
    }

    void open_replay(std::int64_t session) {
        bool exists = false;
        try {
            exists = db::SessionStore(hub_->options().db_path).find(session).has_value();
        } catch (const std::exception&) {
            exists = false;  // an unreadable store has no session to show
        }
        if (!exists) {
            return refuse(proto::ErrorCode::not_found,
                          "hello.replay: no recorded session " + std::to_string(session));
        }
        role_gauge_->fetch_sub(1);
        role_gauge_ = &hub_->metrics().replay_viewers;
        role_gauge_->fetch_add(1);
        replay_ = std::make_unique<ReplayViewer>(hub_->jobs(), hub_->options().db_path, session,
                                                 id_, weak_from_this());
    }

    // --- writing -----------------------------------------------------------------------------

    void queue_control(const SharedBytes& message) {
        if (closing_)
            return;
        queue_.push_control(message);
        if (queue_.control_backlog() > hub_->options().max_control_backlog)
            return drop_stalled();
        write_next();
    }

    void queue_frame(const SharedBytes& frame) {
        if (closing_)
            return;
        if (writing_ && Clock::now() - write_started_ > stall_limit())
            return drop_stalled();
        const auto dropped = queue_.frames_dropped();
        queue_.offer_frame(frame);
        if (queue_.frames_dropped() != dropped)
            hub_->metrics().frames_dropped.fetch_add(1, std::memory_order_relaxed);
        write_next();
    }

    Clock::duration stall_limit() const {
        return std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(hub_->options().stall_timeout_s));
    }

    void report_queued_bytes() {
        const auto now = queue_.queued_bytes();
        hub_->metrics().queued_bytes.fetch_add(
            static_cast<std::int64_t>(now) - static_cast<std::int64_t>(reported_queued_bytes_),
            std::memory_order_relaxed);
        reported_queued_bytes_ = now;
    }

    void write_next() {
        if (writing_) {
            report_queued_bytes();
            return;
        }
        auto next = queue_.take();
        report_queued_bytes();
        if (!next) {
            if (close_after_write_)
                start_close(*std::exchange(close_after_write_, std::nullopt));
            return;
        }
        writing_ = true;
        write_started_ = Clock::now();
        ws_.binary(next->binary);
        const auto* data = next->data.get();
        ws_.async_write(
            asio::buffer(*data),
            [self = shared_from_this(), keep = std::move(next->data), binary = next->binary](
                beast::error_code ec, std::size_t) { self->on_write(ec, binary); });
    }

    void on_write(beast::error_code ec, bool binary) {
        writing_ = false;
        if (ec) {
            beast::error_code ignored;
            beast::get_lowest_layer(ws_).socket().close(ignored);  // ends the read as well
            return;
        }
        if (binary)
            hub_->metrics().frames_sent.fetch_add(1, std::memory_order_relaxed);
        if (close_after_write_) {
            start_close(*std::exchange(close_after_write_, std::nullopt));
            return;
        }
        if (!closing_)
            write_next();
    }

    websocket::stream<beast::tcp_stream> ws_;
    beast::flat_buffer buffer_;
    std::shared_ptr<Hub> hub_;
    const std::int64_t id_;
    RateLimiter rate_;
    RateLimiter refusals_;  // how many rate-limited messages are tolerated
    std::shared_ptr<Mission> mission_;
    std::unique_ptr<ReplayViewer> replay_;
    std::atomic<std::int64_t>* role_gauge_ = nullptr;

    OutboundQueue queue_;
    std::size_t reported_queued_bytes_ = 0;
    bool writing_ = false;
    Clock::time_point write_started_;
    std::optional<websocket::close_code> close_after_write_;
    bool admitted_ = false;
    bool accepted_ = false;
    bool closing_ = false;
};

}  // namespace

void serve_websocket(tcp::socket socket, http::request<http::string_body> request,
                     std::shared_ptr<Hub> hub) {
    std::make_shared<WebSocketConnection>(std::move(socket), std::move(hub))
        ->run(std::move(request));
}

}  // namespace server
