#include "http_server.hpp"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/version.hpp>
#include <chrono>
#include <csignal>
#include <iostream>
#include <stdexcept>

#include "static_files.hpp"

namespace server {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;

namespace {

using Response = http::response<http::string_body>;

// What a reply needs to know of the request it answers.
struct Asked {
    unsigned version = 11;
    bool keep_alive = false;
    http::verb method = http::verb::get;
};

Response text_response(const Asked& request, http::status status, std::string body,
                       std::string_view type = "text/plain; charset=utf-8") {
    Response response{status, request.version};
    response.set(http::field::server, "swarmpilot");
    response.set(http::field::content_type, type);
    response.keep_alive(request.keep_alive);
    response.body() = std::move(body);
    response.prepare_payload();
    return response;
}

http::message_generator file_response(const Asked& request, const std::filesystem::path& file) {
    http::file_body::value_type body;
    beast::error_code ec;
    body.open(file.c_str(), beast::file_mode::scan, ec);
    if (ec) {
        return text_response(request, http::status::not_found, "not found\n");
    }
    const auto size = body.size();
    if (request.method == http::verb::head) {
        http::response<http::empty_body> head{http::status::ok, request.version};
        head.set(http::field::content_type, content_type_for(file));
        head.content_length(size);
        head.keep_alive(request.keep_alive);
        return head;
    }
    http::response<http::file_body> response{std::piecewise_construct,
                                             std::make_tuple(std::move(body)),
                                             std::make_tuple(http::status::ok, request.version)};
    response.set(http::field::server, "swarmpilot");
    response.set(http::field::content_type, content_type_for(file));
    // The console is served from the working tree: revalidate so an update shows at once.
    response.set(http::field::cache_control, "no-cache");
    response.content_length(size);
    response.keep_alive(request.keep_alive);
    return response;
}

http::message_generator handle_request(const http::request<http::string_body>& request,
                                       const std::filesystem::path& web_dir) {
    const Asked asked{request.version(), request.keep_alive(), request.method()};
    if (asked.method != http::verb::get && asked.method != http::verb::head) {
        auto response =
            text_response(asked, http::status::method_not_allowed, "method not allowed\n");
        response.set(http::field::allow, "GET, HEAD");
        return response;
    }
    if (request.target() == "/healthz") {
        return text_response(asked, http::status::ok, "ok\n");
    }
    const auto file = resolve_static_file(web_dir, request.target());
    if (!file) {
        return text_response(asked, http::status::not_found, "not found\n");
    }
    return file_response(asked, *file);
}

// One HTTP connection: read a request, answer it, repeat while keep-alive.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
public:
    HttpSession(tcp::socket&& socket, const ServerOptions& options)
        : stream_(std::move(socket)), options_(options) {}

    void start() {
        asio::dispatch(stream_.get_executor(),
                       beast::bind_front_handler(&HttpSession::read, shared_from_this()));
    }

private:
    void read() {
        parser_.emplace();
        parser_->header_limit(static_cast<std::uint32_t>(options_.max_header_bytes));
        parser_->body_limit(options_.max_body_bytes);
        stream_.expires_after(std::chrono::seconds(options_.request_timeout_s));
        http::async_read(stream_, buffer_, *parser_,
                         beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
    }

    void on_read(beast::error_code ec, std::size_t) {
        if (ec == http::error::end_of_stream) {
            return close();
        }
        if (ec) {
            return reply_to_bad_request(ec);
        }
        auto request = parser_->release();
        const bool keep_alive = request.keep_alive();
        write(handle_request(request, options_.web_dir), keep_alive);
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
        beast::async_write(
            stream_, std::move(message),
            [self = shared_from_this(), keep_alive](beast::error_code ec, std::size_t) {
                if (ec || !keep_alive) {
                    return self->close();
                }
                self->read();
            });
    }

    void close() {
        beast::error_code ignored;
        stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    }

    beast::tcp_stream stream_;
    beast::flat_buffer buffer_;
    const ServerOptions& options_;
    std::optional<http::request_parser<http::string_body>> parser_;
};

}  // namespace

struct HttpServer::Impl {
    // The signals are caught from construction on, before the URL is printed, so that a SIGTERM
    // sent by whoever read the URL always ends in a clean stop.
    explicit Impl(ServerOptions o)
        : options(std::move(o)), acceptor(io), signals(io, SIGINT, SIGTERM) {}

    void listen() {
        beast::error_code ec;
        const auto address = asio::ip::make_address(options.host, ec);
        if (ec) {
            throw std::runtime_error("invalid --host '" + options.host + "': " + ec.message());
        }
        const tcp::endpoint endpoint{address, options.port};
        acceptor.open(endpoint.protocol());
        acceptor.set_option(asio::socket_base::reuse_address(true));
        acceptor.bind(endpoint, ec);
        if (ec) {
            throw std::runtime_error("cannot listen on " + options.host + ":" +
                                     std::to_string(options.port) + ": " + ec.message());
        }
        acceptor.listen(asio::socket_base::max_listen_connections);
    }

    void accept() {
        acceptor.async_accept(asio::make_strand(io), [this](beast::error_code ec, tcp::socket s) {
            if (ec) {
                return;  // the acceptor was closed: shutting down
            }
            s.set_option(tcp::no_delay(true), ec);
            std::make_shared<HttpSession>(std::move(s), options)->start();
            accept();
        });
    }

    void stop() {
        asio::post(io, [this] {
            beast::error_code ignored;
            acceptor.close(ignored);
            signals.cancel(ignored);
            io.stop();
        });
    }

    ServerOptions options;
    asio::io_context io;
    tcp::acceptor acceptor;
    asio::signal_set signals;
};

HttpServer::HttpServer(ServerOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
    impl_->listen();
}

HttpServer::~HttpServer() = default;

std::uint16_t HttpServer::port() const {
    return impl_->acceptor.local_endpoint().port();
}

void HttpServer::run() {
    impl_->signals.async_wait([this](beast::error_code ec, int) {
        if (!ec) {
            impl_->stop();
        }
    });
    impl_->accept();
    impl_->io.run();
}

void HttpServer::stop() {
    impl_->stop();
}

}  // namespace server
