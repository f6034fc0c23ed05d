#include "live/transport/http_connection.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/ssl/context.hpp>
#include <boost/asio/ssl/stream_base.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core/bind_handler.hpp>
#include <boost/beast/core/detect_ssl.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/parser.hpp>
#include <boost/beast/http/read.hpp>
#include <boost/beast/http/write.hpp>
#include <boost/beast/websocket/rfc6455.hpp>
#include <cctype>
#include <chrono>
#include <optional>

#include "live/server_options.hpp"
#include "live/server_role.hpp"
#include "live/transport/http_responses.hpp"
#include "live/transport/request_target.hpp"
#include "live/transport/static_files.hpp"
#include "live/transport/transport.hpp"
#include "proto/foxglove_protocol.hpp"

namespace server {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;

// RFC 6455 4.1: the key is 16 random bytes in base64, so 22 base64 characters and "==" (Beast
// checks only its length).
bool is_websocket_key(std::string_view key) {
    if (key.size() != 24 || !key.ends_with("=="))
        return false;
    return std::all_of(key.begin(), key.end() - 2, [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '/';
    });
}

// Over PlainStream or TlsStream (transport.hpp), the same requests and answers.
template <class Stream>
class HttpConnection : public std::enable_shared_from_this<HttpConnection<Stream>> {
public:
    HttpConnection(Stream&& stream, std::shared_ptr<Hub> hub, ConnectionLimits::Hold hold)
        : stream_(std::move(stream)), hub_(std::move(hub)), hold_(std::move(hold)) {}

    void start() {
        asio::dispatch(stream_.get_executor(),
                       beast::bind_front_handler(&HttpConnection::read, this->shared_from_this()));
    }

private:
    const ServerOptions& options() const { return hub_->options(); }

    void read() {
        parser_.emplace();
        parser_->header_limit(static_cast<std::uint32_t>(options().max_header_bytes));
        parser_->body_limit(options().max_body_bytes);
        tcp().expires_after(std::chrono::seconds(options().request_timeout_s));
        http::async_read(
            stream_, buffer_, *parser_,
            beast::bind_front_handler(&HttpConnection::on_read, this->shared_from_this()));
    }

    void on_read(beast::error_code ec, std::size_t) {
        if (ec == http::error::end_of_stream)
            return close();
        if (ec)
            return reply_to_bad_request(ec);
        Request request = parser_->release();
        const Asked asked{request.version(), request.keep_alive(), request.method()};
        if (beast::websocket::is_upgrade(request))
            return upgrade(std::move(request), asked);
        if (auto job = hub_->role().answer_later(api_request(request), *hub_))
            return run_job(std::move(*job), asked);
        write(respond(request, asked), asked.keep_alive);
    }

    ApiRequest api_request(const Request& request) const {
        return {std::string(request.method_string()),
                std::string(request.target()),
                request.body(),
                std::string(request[http::field::authorization]),
                std::string(request[http::field::origin]),
                hold_->address()};
    }

    // Off the socket threads: the answer may need a re-simulation.
    void run_job(ApiJob job, Asked asked) {
        hub_->jobs().post([self = this->shared_from_this(), job = std::move(job), asked] {
            auto reply = std::make_shared<ApiReply>(job());
            asio::post(self->stream_.get_executor(), [self, reply, asked] {
                self->write(api_response(asked, *reply), asked.keep_alive);
            });
        });
    }

    void upgrade(Request request, const Asked& asked) {
        if (path_of(request.target()) != "/ws") {
            return write(text_response(asked, http::status::not_found, "no WebSocket here\n"),
                         false);
        }
        if (!hub_->allows_origin(request[http::field::origin])) {
            hub_->metrics().refused_origin.fetch_add(1);
            return write(text_response(asked, http::status::forbidden,
                                       "origin not allowed (see --allow-origin)\n"),
                         false);
        }
        if (!is_websocket_key(request[http::field::sec_websocket_key])) {
            return write(text_response(asked, http::status::bad_request,
                                       "Sec-WebSocket-Key: must be 16 bytes in base64\n"),
                         false);
        }
        const auto subprotocol =
            proto::foxglove::choose_subprotocol(request[http::field::sec_websocket_protocol]);
        if (subprotocol)
            return upgrade_to_foxglove(std::move(request), asked, *subprotocol);
        tcp().expires_never();
        hold_->upgraded();
        hub_->role().serve_native(take_transport(), std::move(request), hub_, std::move(hold_));
    }

    // A Foxglove client says in the URL what a native one says in its hello: ?mission=ID
    // (default: the first mission) and ?token=T for the operator role; on an edge ?node=NAME
    // where ids repeat. A wrong token or mission is refused before the upgrade, with the reason
    // in the body.
    void upgrade_to_foxglove(Request request, const Asked& asked, const std::string& subprotocol) {
        const auto target = RequestTarget::parse(request.target());
        const auto query = [&](std::string_view key) {
            return target ? target->query_value(key) : std::nullopt;
        };
        FoxgloveAsk ask{subprotocol, query("mission"), query("token"), query("node"),
                        hold_->address()};
        auto request_ptr = std::make_shared<Request>(std::move(request));
        hub_->role().admit_foxglove(
            hub_, std::move(ask),
            [self = this->shared_from_this(), request_ptr, asked](auto answer) {
                asio::post(self->stream_.get_executor(),
                           [self, request_ptr, asked, answer = std::move(answer)] {
                               if (!answer.serve)
                                   return self->refuse_foxglove(asked, answer.status, answer.error);
                               self->tcp().expires_never();
                               self->hold_->upgraded();
                               answer.serve(self->take_transport(), std::move(*request_ptr),
                                            std::move(self->hold_));
                           });
            });
    }

    void refuse_foxglove(const Asked& asked, int status, const std::string& error) {
        write(text_response(asked, static_cast<http::status>(status), error + "\n"), false);
    }

    http::message_generator respond(const Request& request, const Asked& asked) {
        if (auto reply = hub_->role().answer(api_request(request), *hub_))
            return api_response(asked, *reply);
        if (path_of(request.target()) == "/ws")
            return text_response(asked, http::status::upgrade_required, "WebSocket only\n");
        if (asked.method != http::verb::get && asked.method != http::verb::head) {
            auto response =
                text_response(asked, http::status::method_not_allowed, "method not allowed\n");
            response.set(http::field::allow, "GET, HEAD");
            return response;
        }
        const auto file = resolve_static_file(options().web_dir, request.target());
        if (!file)
            return text_response(asked, http::status::not_found, "not found\n");
        return file_response(asked, request, *file);
    }

    void reply_to_bad_request(beast::error_code ec) {
        if (ec == http::error::header_limit || ec == http::error::body_limit) {
            auto status = ec == http::error::header_limit
                              ? http::status::request_header_fields_too_large
                              : http::status::payload_too_large;
            write(text_response(Asked{}, status, "too large\n"), false);
            return;
        }
        close();  // timeouts, resets and garbage: nothing worth answering
    }

    void write(http::message_generator message, bool keep_alive) {
        tcp().expires_after(std::chrono::seconds(options().request_timeout_s * 4));
        beast::async_write(
            stream_, std::move(message),
            [self = this->shared_from_this(), keep_alive](beast::error_code ec, std::size_t) {
                if (ec || !keep_alive)
                    return self->close();
                self->read();
            });
    }

    // Over TLS this ends without a close_notify: the response's length or Connection: close
    // already told the client where it ends.
    void close() {
        beast::error_code ignored;
        tcp().socket().shutdown(tcp::socket::shutdown_send, ignored);
    }

    beast::tcp_stream& tcp() { return beast::get_lowest_layer(stream_); }

    // The connection for a WebSocket to take over.
    Transport take_transport() {
        if constexpr (std::is_same_v<Stream, PlainStream>)
            return Transport(stream_.release_socket());
        else
            return Transport(std::in_place_type<TlsStream>, std::move(stream_));
    }

    Stream stream_;
    beast::flat_buffer buffer_;
    std::shared_ptr<Hub> hub_;
    ConnectionLimits::Hold hold_;
    std::optional<http::request_parser<http::string_body>> parser_;
};

// A connection over the limits: what it sent is read (so that closing does not reset the
// connection under the reply), it gets a 503, and it is closed, within a second in all. At most
// kMaxRefusingAtOnce are in hand at once (server_options.hpp).
class RefusedConnection : public std::enable_shared_from_this<RefusedConnection> {
public:
    RefusedConnection(tcp::socket&& socket, std::string reply)
        : stream_(std::move(socket)), reply_(std::move(reply)) {}
    ~RefusedConnection() { in_hand_.fetch_sub(1); }

    static bool take_one() {
        if (in_hand_.fetch_add(1) < kMaxRefusingAtOnce)
            return true;
        in_hand_.fetch_sub(1);
        return false;
    }

    void start() {
        stream_.expires_after(std::chrono::milliseconds(500));
        stream_.async_read_some(asio::buffer(sink_), [self = shared_from_this()](beast::error_code,
                                                                                 std::size_t) {
            self->stream_.expires_after(std::chrono::milliseconds(500));
            asio::async_write(
                self->stream_, asio::buffer(self->reply_), [self](beast::error_code, std::size_t) {
                    beast::error_code ignored;
                    self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
                    self->stream_.socket().close(ignored);
                });
        });
    }

private:
    static inline std::atomic<std::size_t> in_hand_{0};
    beast::tcp_stream stream_;
    std::string reply_;
    std::array<char, 4096> sink_{};
};

// A connection to a TLS server: its first bytes must be a TLS handshake, which must complete
// within --handshake-timeout; then it is an HttpConnection over TLS. A plain-text request gets a
// plain-text 400 that says to use https, and is closed.
class TlsAcceptor : public std::enable_shared_from_this<TlsAcceptor> {
public:
    TlsAcceptor(tcp::socket&& socket, std::shared_ptr<Hub> hub, ConnectionLimits::Hold hold)
        : plain_(std::move(socket)), hub_(std::move(hub)), hold_(std::move(hold)) {}

    void start() {
        plain_.expires_after(std::chrono::seconds(hub_->options().handshake_timeout_s));
        beast::async_detect_ssl(plain_, buffer_,
                                [self = shared_from_this()](beast::error_code ec, bool tls) {
                                    if (ec)
                                        return self->close();
                                    if (!tls)
                                        return self->refuse_plain_text();
                                    self->handshake();
                                });
    }

private:
    void handshake() {
        tls_.emplace(std::move(plain_), *hub_->tls());
        // The bytes the detection read are the handshake's first. (Beast 1.81 constrains this
        // overload's handler to one argument though it passes two: the default satisfies both.)
        tls_->async_handshake(asio::ssl::stream_base::server, buffer_.cdata(),
                              [self = shared_from_this()](beast::error_code ec, std::size_t = 0) {
                                  if (ec) {
                                      beast::error_code ignored;
                                      beast::get_lowest_layer(*self->tls_).socket().close(ignored);
                                      return;
                                  }
                                  std::make_shared<HttpConnection<TlsStream>>(
                                      std::move(*self->tls_), self->hub_, std::move(self->hold_))
                                      ->start();
                              });
    }

    void refuse_plain_text() {
        static const std::string reply = [] {
            const std::string body = "this server speaks TLS only: use https:// (or wss://)\n";
            return "HTTP/1.1 400 Bad Request\r\nServer: swarmpilot\r\nContent-Type: text/plain; "
                   "charset=utf-8\r\nContent-Length: " +
                   std::to_string(body.size()) + "\r\nConnection: close\r\n\r\n" + body;
        }();
        asio::async_write(
            plain_, asio::buffer(reply),
            [self = shared_from_this()](beast::error_code, std::size_t) { self->close(); });
    }

    void close() {
        beast::error_code ignored;
        plain_.socket().shutdown(tcp::socket::shutdown_send, ignored);
        plain_.socket().close(ignored);
    }

    beast::tcp_stream plain_;
    std::optional<TlsStream> tls_;
    beast::flat_buffer buffer_;
    std::shared_ptr<Hub> hub_;
    ConnectionLimits::Hold hold_;
};

std::string refusal_reply(ConnectionLimits::Refusal why) {
    const std::string body = why == ConnectionLimits::Refusal::per_ip
                                 ? "too many connections from your address (--max-per-ip)\n"
                                 : "too many connections (--max-http-connections)\n";
    return "HTTP/1.1 503 Service Unavailable\r\nServer: swarmpilot\r\nRetry-After: 1\r\n"
           "Content-Type: text/plain; charset=utf-8\r\nContent-Length: " +
           std::to_string(body.size()) + "\r\nConnection: close\r\n\r\n" + body;
}

}  // namespace

void refuse_http(tcp::socket socket, ConnectionLimits::Refusal why) {
    if (!RefusedConnection::take_one()) {
        beast::error_code ignored;
        socket.close(ignored);
        return;
    }
    std::make_shared<RefusedConnection>(std::move(socket), refusal_reply(why))->start();
}

void serve_http(tcp::socket socket, std::shared_ptr<Hub> hub, ConnectionLimits::Hold hold) {
    if (hub->tls()) {
        std::make_shared<TlsAcceptor>(std::move(socket), std::move(hub), std::move(hold))->start();
        return;
    }
    std::make_shared<HttpConnection<PlainStream>>(PlainStream(std::move(socket)), std::move(hub),
                                                  std::move(hold))
        ->start();
}

}  // namespace server
