#include "live/http_connection.hpp"

#include <algorithm>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core/bind_handler.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/parser.hpp>
#include <boost/beast/http/read.hpp>
#include <boost/beast/http/write.hpp>
#include <boost/beast/websocket/rfc6455.hpp>
#include <cctype>
#include <chrono>
#include <optional>

#include "live/api_routes.hpp"
#include "live/foxglove_connection.hpp"
#include "live/http_responses.hpp"
#include "live/operator_token.hpp"
#include "live/request_target.hpp"
#include "live/static_files.hpp"
#include "live/websocket_connection.hpp"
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

class HttpConnection : public std::enable_shared_from_this<HttpConnection> {
public:
    HttpConnection(tcp::socket&& socket, std::shared_ptr<Hub> hub)
        : stream_(std::move(socket)), hub_(std::move(hub)) {}

    void start() {
        asio::dispatch(stream_.get_executor(),
                       beast::bind_front_handler(&HttpConnection::read, shared_from_this()));
    }

private:
    const ServerOptions& options() const { return hub_->options(); }

    void read() {
        parser_.emplace();
        parser_->header_limit(static_cast<std::uint32_t>(options().max_header_bytes));
        parser_->body_limit(options().max_body_bytes);
        stream_.expires_after(std::chrono::seconds(options().request_timeout_s));
        http::async_read(stream_, buffer_, *parser_,
                         beast::bind_front_handler(&HttpConnection::on_read, shared_from_this()));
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
        if (auto job = session_api_job(api_request(request), *hub_))
            return run_job(std::move(*job), asked);
        write(respond(request, asked), asked.keep_alive);
    }

    static ApiRequest api_request(const Request& request) {
        return {std::string(request.method_string()), std::string(request.target()), request.body(),
                std::string(request[http::field::authorization]),
                std::string(request[http::field::origin])};
    }

    // Off the socket threads: the answer may need a re-simulation.
    void run_job(ApiJob job, Asked asked) {
        hub_->jobs().post([self = shared_from_this(), job = std::move(job), asked] {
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
        stream_.expires_never();
        serve_websocket(stream_.release_socket(), std::move(request), hub_);
    }

    // A Foxglove client says in the URL what a native one says in its hello: ?mission=ID
    // (default: the first mission) and ?token=T for the operator role. A wrong token or mission
    // is refused before the upgrade, with the reason in the body.
    void upgrade_to_foxglove(Request request, const Asked& asked, const std::string& subprotocol) {
        const auto target = RequestTarget::parse(request.target());
        const auto mission_text = target ? target->query_value("mission") : std::nullopt;
        const auto token = target ? target->query_value("token") : std::nullopt;
        std::shared_ptr<Mission> mission;
        if (!mission_text) {
            mission = hub_->missions().default_mission();
        } else if (const auto id = parse_id(*mission_text)) {
            mission = hub_->missions().find(*id);
        }
        if (!mission) {
            return write(text_response(asked, http::status::not_found,
                                       "mission: no mission " + mission_text.value_or("") + "\n"),
                         false);
        }
        if (token && !tokens_equal(*token, options().operator_token)) {
            hub_->metrics().refused_token.fetch_add(1);
            return write(
                text_response(asked, http::status::forbidden, "token: not the operator token\n"),
                false);
        }
        stream_.expires_never();
        serve_foxglove(stream_.release_socket(), std::move(request), hub_,
                       {subprotocol, std::move(mission), token.has_value()});
    }

    http::message_generator respond(const Request& request, const Asked& asked) {
        if (auto reply = handle_api(api_request(request), *hub_))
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
        stream_.expires_after(std::chrono::seconds(options().request_timeout_s * 4));
        beast::async_write(
            stream_, std::move(message),
            [self = shared_from_this(), keep_alive](beast::error_code ec, std::size_t) {
                if (ec || !keep_alive)
                    return self->close();
                self->read();
            });
    }

    void close() {
        beast::error_code ignored;
        stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    }

    beast::tcp_stream stream_;
    beast::flat_buffer buffer_;
    std::shared_ptr<Hub> hub_;
    std::optional<http::request_parser<http::string_body>> parser_;
};

}  // namespace

void serve_http(tcp::socket socket, std::shared_ptr<Hub> hub) {
    std::make_shared<HttpConnection>(std::move(socket), std::move(hub))->start();
}

}  // namespace server
