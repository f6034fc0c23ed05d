#include "live/transport/websocket_session.hpp"

#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include "proto/messages.hpp"

namespace server {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kRefusalBurst = 250;  // rate-limited messages tolerated at once
// How long a client refused for a full server (--max-clients) is told to wait: long enough that a
// burst of them does not come back at once, short enough that a freed place is soon taken.
constexpr int kFullRetryAfterSeconds = 5;

// The close frame's reason, for the client to read: a full server says when to try again.
websocket::close_reason reason_for(websocket::close_code code) {
    if (code != websocket::close_code::try_again_later)
        return code;
    return {code, "the server is full (--max-clients); retry after " +
                      std::to_string(kFullRetryAfterSeconds) + " s"};
}

using PlainWs = websocket::stream<PlainStream>;
using TlsWs = websocket::stream<TlsStream>;

std::variant<PlainWs, TlsWs> websocket_over(Transport&& transport) {
    if (auto* socket = std::get_if<asio::ip::tcp::socket>(&transport))
        return std::variant<PlainWs, TlsWs>(std::in_place_index<0>, std::move(*socket));
    return std::variant<PlainWs, TlsWs>(std::in_place_index<1>,
                                        std::move(std::get<TlsStream>(transport)));
}

asio::any_io_executor executor_of(std::variant<PlainWs, TlsWs>& ws) {
    return std::visit([](auto& w) -> asio::any_io_executor { return w.get_executor(); }, ws);
}

}  // namespace

WebSocketSession::WebSocketSession(Transport&& transport, std::shared_ptr<Hub> hub,
                                   WireProtocol protocol)
    : ws_(websocket_over(std::move(transport))),
      hub_(std::move(hub)),
      protocol_(protocol),
      id_(hub_->new_client_id()),
      rate_(hub_->options().message_rate, hub_->options().message_burst),
      refusals_(hub_->options().message_rate, kRefusalBurst),
      greeting_deadline_(executor_of(ws_)) {}

WebSocketSession::~WebSocketSession() {
    hub_->metrics().queued_bytes.fetch_sub(static_cast<std::int64_t>(reported_queued_bytes_));
}

void WebSocketSession::start(Request request, std::optional<std::string> subprotocol,
                             ConnectionLimits::Hold hold) {
    using namespace std::chrono;
    hold_ = std::move(hold);
    counted_ = hub_->add_websocket(id_, weak_from_this());
    on_ws([&](auto& ws) {
        beast::get_lowest_layer(ws).expires_never();  // the websocket's own timeouts take over
        ws.set_option(websocket::stream_base::timeout{seconds(hub_->options().handshake_timeout_s),
                                                      seconds(hub_->options().idle_timeout_s),
                                                      true});  // keep-alive pings
        ws.set_option(websocket::stream_base::decorator([subprotocol](websocket::response_type& r) {
            r.set(http::field::server, "swarmpilot");
            if (subprotocol)
                r.set(http::field::sec_websocket_protocol, *subprotocol);
        }));
        ws.read_message_max(hub_->options().max_message_bytes);
        ws.async_accept(request,
                        [self = shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
    });
}

void WebSocketSession::shut_down() {
    asio::post(executor_of(ws_), [self = shared_from_this()] {
        self->close_with(websocket::close_code::going_away);
    });
}

void WebSocketSession::post_work(std::function<void()> work) {
    asio::post(executor_of(ws_), std::move(work));
}

void WebSocketSession::count_as(std::atomic<std::int64_t>* gauge) {
    if (role_gauge_)
        role_gauge_->fetch_sub(1);
    role_gauge_ = gauge;
    if (role_gauge_)
        role_gauge_->fetch_add(1);
}

// --- lifecycle -------------------------------------------------------------------------------

void WebSocketSession::on_accept(beast::error_code ec) {
    if (ec)
        return finish();
    accepted_ = true;
    if (!counted_) {
        hub_->metrics().refused_full.fetch_add(1);
        return close_with(websocket::close_code::try_again_later);
    }
    wire().connections_accepted.fetch_add(1);
    count_as(&hub_->metrics().unjoined);
    if (needs_greeting())
        arm_greeting_deadline();
    on_open();
    read();
}

void WebSocketSession::arm_greeting_deadline() {
    greeting_deadline_.expires_after(std::chrono::seconds(hub_->options().handshake_timeout_s));
    greeting_deadline_.async_wait([self = shared_from_this()](beast::error_code ec) {
        if (ec || self->closing_)
            return;  // greeted (cancelled) or closing anyway
        self->wire().closed_handshake.fetch_add(1);
        self->close_with(websocket::close_code::policy_error);
    });
}

void WebSocketSession::greeted() {
    greeting_deadline_.cancel();
}

// Runs once, when the read loop ends: every other path closes the socket or the websocket,
// which ends the read with an error.
void WebSocketSession::finish() {
    if (finished_)
        return;
    finished_ = true;
    if (counted_)
        hub_->remove_websocket(id_);
    greeting_deadline_.cancel();
    on_finish();
    count_as(nullptr);
    closing_ = true;
}

void WebSocketSession::close_with(websocket::close_code code) {
    if (closing_)
        return;
    closing_ = true;
    if (!accepted_) {
        close_transport();
        return;
    }
    if (writing_) {
        close_after_write_ = code;  // one write at a time, and the close frame is a write
        return;
    }
    start_close(code);
}

void WebSocketSession::start_close(websocket::close_code code) {
    on_ws([&](auto& ws) {
        ws.async_close(reason_for(code), [self = shared_from_this()](beast::error_code) {
            // The read loop sees the close and finishes the connection.
        });
    });
}

// A client that cannot keep up: no close frame can get through its full buffers, so the socket
// is closed under it; its pending read and write end with an error.
void WebSocketSession::drop_stalled() {
    wire().closed_stalled.fetch_add(1);
    closing_ = true;
    close_transport();
}

void WebSocketSession::close_transport() {
    on_ws([](auto& ws) {
        beast::error_code ignored;
        beast::get_lowest_layer(ws).socket().close(ignored);
    });
}

// --- reading ---------------------------------------------------------------------------------

void WebSocketSession::read() {
    on_ws([&](auto& ws) {
        ws.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t n) {
            self->on_read(ec, n);
        });
    });
}

void WebSocketSession::on_read(beast::error_code ec, std::size_t) {
    if (ec) {
        if (ec == websocket::error::message_too_big)
            wire().closed_oversize.fetch_add(1);  // Beast closes with 1009
        if (ec == beast::error::timeout)
            wire().closed_idle.fetch_add(1);  // not even a pong within --idle-timeout
        return finish();
    }
    const bool binary = !on_ws([](auto& ws) { return ws.got_text(); });
    std::string data = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    if (binary && !accepts_binary()) {
        wire().closed_binary.fetch_add(1);
        close_with(websocket::close_code::unknown_data);
        return read();  // to see the close through
    }
    if (!closing_ && within_rate()) {
        if (data.size() > proto::kMaxTextMessageBytes) {
            refuse(proto::ErrorCode::too_large, "message: " + std::to_string(data.size()) +
                                                    " bytes, over the limit of " +
                                                    std::to_string(proto::kMaxTextMessageBytes));
        } else {
            on_message(std::move(data), binary);
        }
    }
    read();
}

// Refusals have a bucket of their own (the rate, bursts of kRefusalBurst): a client that goes on
// sending at more than twice the rate after being told, or sends more than both buckets hold at
// once, is closed (1008) rather than answered forever.
bool WebSocketSession::within_rate() {
    if (rate_.allow(Clock::now()))
        return true;
    if (!refusals_.allow(Clock::now())) {
        wire().closed_flooding.fetch_add(1);
        close_with(websocket::close_code::policy_error);
        return false;
    }
    refuse(proto::ErrorCode::rate_limited,
           "more than " + std::to_string(static_cast<int>(hub_->options().message_rate)) +
               " messages a second; this one was dropped");
    return false;
}

// --- writing ---------------------------------------------------------------------------------

void WebSocketSession::queue_control(const SharedBytes& message, bool binary) {
    if (closing_)
        return;
    queue_.push_control(message, binary);
    if (queue_.control_backlog() > hub_->options().max_control_backlog)
        return drop_stalled();
    write_next();
}

void WebSocketSession::queue_frame(const SharedBytes& frame) {
    queue_frame(std::vector<SharedBytes>{frame});
}

void WebSocketSession::queue_frame(std::vector<SharedBytes> parts) {
    if (closing_)
        return;
    if (writing_ && Clock::now() - write_started_ > stall_limit())
        return drop_stalled();
    const auto dropped = queue_.frames_dropped();
    queue_.offer_frame(std::move(parts));
    if (queue_.frames_dropped() != dropped)
        wire().frames_dropped.fetch_add(1, std::memory_order_relaxed);
    write_next();
}

Clock::duration WebSocketSession::stall_limit() const {
    return std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(hub_->options().stall_timeout_s));
}

void WebSocketSession::report_queued_bytes() {
    const auto now = queue_.queued_bytes();
    hub_->metrics().queued_bytes.fetch_add(
        static_cast<std::int64_t>(now) - static_cast<std::int64_t>(reported_queued_bytes_),
        std::memory_order_relaxed);
    reported_queued_bytes_ = now;
}

void WebSocketSession::write_next() {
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
    const auto* data = next->data.get();
    on_ws([&](auto& ws) {
        ws.binary(next->binary);
        ws.async_write(
            asio::buffer(*data),
            [self = shared_from_this(), keep = std::move(next->data), frame = next->frame_start](
                beast::error_code ec, std::size_t) { self->on_write(ec, frame); });
    });
}

void WebSocketSession::on_write(beast::error_code ec, bool frame) {
    writing_ = false;
    if (ec) {
        close_transport();  // ends the read as well
        return;
    }
    if (frame)
        wire().frames_sent.fetch_add(1, std::memory_order_relaxed);
    if (close_after_write_) {
        start_close(*std::exchange(close_after_write_, std::nullopt));
        return;
    }
    if (!closing_)
        write_next();
}

}  // namespace server
