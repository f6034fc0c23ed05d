#pragma once
// What every WebSocket on /ws does alike, whatever protocol it speaks (the native one of
// PROTOCOL.md, or Foxglove's): the handshake, the read loop with its rate limit and size limit,
// one write in flight from an OutboundQueue (control kept, frames latest-wins), closing slow
// clients, and the counters of its protocol. A protocol derives from it and says what a message
// means. Included by the WebSocket .cpp files only (it brings Beast in).
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/beast/websocket/ssl.hpp>
#include <boost/beast/websocket/stream.hpp>
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "live/hub.hpp"
#include "live/transport/outbound_queue.hpp"
#include "live/transport/rate_limiter.hpp"
#include "live/transport/transport.hpp"
#include "proto/error.hpp"

namespace server {

class WebSocketSession : public Closable, public std::enable_shared_from_this<WebSocketSession> {
public:
    using Request = boost::beast::http::request<boost::beast::http::string_body>;
    using CloseCode = boost::beast::websocket::close_code;

    WebSocketSession(Transport&& transport, std::shared_ptr<Hub> hub, WireProtocol protocol);
    ~WebSocketSession() override;

    // Completes the handshake (answering with `subprotocol` when set) and serves the client,
    // keeping its place in the connection limits while it lives.
    void start(Request request, std::optional<std::string> subprotocol,
               ConnectionLimits::Hold hold);

    void shut_down() override;  // Closable: any thread

protected:
    // --- what a protocol says (all on the connection's strand) ---
    virtual void on_open() = 0;  // accepted and admitted: say hello
    // One message that passed the rate and size limits.
    virtual void on_message(std::string data, bool binary) = 0;
    // A message refused before it was read (rate, size): tell the client in the protocol's way.
    virtual void refuse(proto::ErrorCode code, const std::string& message) = 0;
    virtual bool accepts_binary() const = 0;  // false: a binary message closes with 1003
    virtual void on_finish() = 0;             // once, when the connection is gone
    // True when the client must introduce itself (the native hello) before it counts as open:
    // one that has not called greeted() within --handshake-timeout of the upgrade is closed with
    // 1008, so that a client cannot hold a seat without ever saying who it is.
    virtual bool needs_greeting() const = 0;

    // --- what a protocol may do (on the strand, except post_to_strand) ---
    void queue_control(const SharedBytes& message, bool binary = false);
    void queue_frame(const SharedBytes& frame);
    void queue_frame(std::vector<SharedBytes> parts);
    void close_with(CloseCode code);
    void greeted();  // the client introduced itself: the handshake deadline is off
    template <class F>
    void post_to_strand(F&& f) {
        post_work(std::function<void()>(std::forward<F>(f)));
    }
    Hub& hub() { return *hub_; }
    std::int64_t id() const { return id_; }
    const std::string& peer_address() const { return hold_->address(); }  // the client's IP
    bool closing() const { return closing_; }
    ProtocolMetrics& wire() { return hub_->metrics().of(protocol_); }
    // Moves the connection to the role gauge `gauge` (nullptr: none) from the one it had.
    void count_as(std::atomic<std::int64_t>* gauge);

private:
    void post_work(std::function<void()> work);
    void on_accept(boost::beast::error_code ec);
    void arm_greeting_deadline();
    void finish();
    void start_close(CloseCode code);
    void drop_stalled();
    void read();
    void on_read(boost::beast::error_code ec, std::size_t);
    bool within_rate();
    std::chrono::steady_clock::duration stall_limit() const;
    void report_queued_bytes();
    void write_next();
    void on_write(boost::beast::error_code ec, bool frame);

    // Runs `f` on the websocket, whichever transport is under it.
    template <class F>
    decltype(auto) on_ws(F&& f) {
        return std::visit(std::forward<F>(f), ws_);
    }
    void close_transport();  // the TCP socket under it all, at once

    std::variant<boost::beast::websocket::stream<PlainStream>,
                 boost::beast::websocket::stream<TlsStream>>
        ws_;
    boost::beast::flat_buffer buffer_;
    std::shared_ptr<Hub> hub_;
    const WireProtocol protocol_;
    const std::int64_t id_;
    RateLimiter rate_;
    RateLimiter refusals_;  // how many rate-limited messages are tolerated
    boost::asio::steady_timer greeting_deadline_;
    ConnectionLimits::Hold hold_;
    std::atomic<std::int64_t>* role_gauge_ = nullptr;

    OutboundQueue queue_;
    std::size_t reported_queued_bytes_ = 0;
    bool writing_ = false;
    std::chrono::steady_clock::time_point write_started_;
    std::optional<CloseCode> close_after_write_;
    bool counted_ = false;  // in the hub's set of WebSockets (--max-clients)
    bool accepted_ = false;
    bool closing_ = false;
    bool finished_ = false;
};

}  // namespace server
