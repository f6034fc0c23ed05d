#include "http_server.hpp"

#include <algorithm>
#include <atomic>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket/rfc6455.hpp>
#include <cctype>
#include <chrono>
#include <csignal>
#include <stdexcept>
#include <thread>

#include "api_routes.hpp"
#include "static_files.hpp"
#include "websocket_session.hpp"

namespace server {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;

namespace {

// RFC 6455 4.1: the key is 16 random bytes in base64, so 22 base64 characters and "==" (Beast
// checks only its length).
bool is_websocket_key(std::string_view key) {
    if (key.size() != 24 || !key.ends_with("=="))
        return false;
    return std::all_of(key.begin(), key.end() - 2, [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '/';
    });
}

using Request = http::request<http::string_body>;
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
    response.set(http::field::cache_control, "no-store");
    response.keep_alive(request.keep_alive);
    response.body() = std::move(body);
    response.prepare_payload();
    if (request.method == http::verb::head)
        response.body().clear();  // the length stays that of the GET
    return response;
}

http::message_generator file_response(const Asked& request, const Request& raw,
                                      const std::filesystem::path& file) {
    const std::string tag = entity_tag(file);
    if (!tag.empty() && raw[http::field::if_none_match] == tag) {
        http::response<http::empty_body> unchanged{http::status::not_modified, request.version};
        unchanged.set(http::field::server, "swarmpilot");
        unchanged.set(http::field::etag, tag);
        unchanged.keep_alive(request.keep_alive);
        return unchanged;
    }
    http::file_body::value_type body;
    beast::error_code ec;
    body.open(file.c_str(), beast::file_mode::scan, ec);
    if (ec)
        return text_response(request, http::status::not_found, "not found\n");
    const auto size = body.size();
    auto headers = [&](auto& response) {
        response.set(http::field::server, "swarmpilot");
        response.set(http::field::content_type, content_type_for(file));
        // The console is served from the working tree: revalidate (cheaply, by ETag) every time
        // so that an update shows at once.
        response.set(http::field::cache_control, "no-cache");
        response.set(http::field::etag, tag);
        response.set("X-Content-Type-Options", "nosniff");
        response.content_length(size);
        response.keep_alive(request.keep_alive);
    };
    if (request.method == http::verb::head) {
        http::response<http::empty_body> head{http::status::ok, request.version};
        headers(head);
        return head;
    }
    http::response<http::file_body> response{std::piecewise_construct,
                                             std::make_tuple(std::move(body)),
                                             std::make_tuple(http::status::ok, request.version)};
    headers(response);
    return response;
}

// A reply whose body is a file the API wrote for this request: opened, then deleted (the open
// file stays readable until it is sent).
http::message_generator file_reply(const Asked& asked, const ApiReply& reply) {
    http::file_body::value_type body;
    beast::error_code ec;
    body.open(reply.file.c_str(), beast::file_mode::scan, ec);
    std::error_code ignored;
    std::filesystem::remove(reply.file, ignored);
    if (ec)
        return text_response(asked, http::status::internal_server_error, "export failed\n");
    const auto size = body.size();
    http::response<http::file_body> response{std::piecewise_construct,
                                             std::make_tuple(std::move(body)),
                                             std::make_tuple(http::status::ok, asked.version)};
    response.set(http::field::server, "swarmpilot");
    response.set(http::field::content_type, reply.content_type);
    response.set(http::field::content_disposition,
                 "attachment; filename=\"" + reply.download_name + "\"");
    response.content_length(size);
    response.keep_alive(asked.keep_alive);
    return response;
}

http::message_generator api_response(const Asked& asked, const ApiReply& reply) {
    if (!reply.file.empty())
        return file_reply(asked, reply);
    auto response = text_response(asked, static_cast<http::status>(reply.status), reply.body,
                                  reply.content_type);
    if (!reply.allow.empty())
        response.set(http::field::allow, reply.allow);
    return response;
}

std::string path_of(std::string_view target) {
    return std::string(target.substr(0, target.find('?')));
}

// One HTTP connection: read a request, answer it, repeat while keep-alive; an upgrade to /ws
// hands the socket to a WebSocket session.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
public:
    HttpSession(tcp::socket&& socket, std::shared_ptr<Hub> hub)
        : stream_(std::move(socket)), hub_(std::move(hub)) {}

    void start() {
        asio::dispatch(stream_.get_executor(),
                       beast::bind_front_handler(&HttpSession::read, shared_from_this()));
    }

private:
    const ServerOptions& options() const { return hub_->options; }

    void read() {
        parser_.emplace();
        parser_->header_limit(static_cast<std::uint32_t>(options().max_header_bytes));
        parser_->body_limit(options().max_body_bytes);
        stream_.expires_after(std::chrono::seconds(options().request_timeout_s));
        http::async_read(stream_, buffer_, *parser_,
                         beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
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
        hub_->work.post([self = shared_from_this(), job = std::move(job), asked] {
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
        if (!hub_->origins.allows(request[http::field::origin])) {
            hub_->metrics.refused_origin.fetch_add(1);
            return write(text_response(asked, http::status::forbidden,
                                       "origin not allowed (see --allow-origin)\n"),
                         false);
        }
        if (!is_websocket_key(request[http::field::sec_websocket_key])) {
            return write(text_response(asked, http::status::bad_request,
                                       "Sec-WebSocket-Key: must be 16 bytes in base64\n"),
                         false);
        }
        stream_.expires_never();
        run_websocket_session(stream_.release_socket(), std::move(request), hub_);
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

tcp::endpoint endpoint_for(const ServerOptions& options) {
    beast::error_code ec;
    const auto address = asio::ip::make_address(options.host, ec);
    if (ec)
        throw std::runtime_error("invalid --host '" + options.host + "': " + ec.message());
    return {address, options.port};
}

}  // namespace

struct HttpServer::Impl {
    // The signals are caught from construction on, before the URL is printed, so that a SIGTERM
    // sent by whoever read the URL always ends in a clean stop.
    explicit Impl(const ServerOptions& options)
        : acceptor(io), signals(io, SIGINT, SIGTERM), shutdown_timer(io) {
        listen(endpoint_for(options), options);
        bound_port = acceptor.local_endpoint().port();
        hub = std::make_shared<Hub>(io, options, bound_port);
        hub->missions.create(sim::load_scenario(options.scenario), "", false);
    }

    void listen(const tcp::endpoint& endpoint, const ServerOptions& options) {
        beast::error_code ec;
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
            if (ec)
                return;  // the acceptor was closed: shutting down
            s.set_option(tcp::no_delay(true), ec);
            s.set_option(asio::socket_base::send_buffer_size(hub->options.send_buffer_bytes), ec);
            std::make_shared<HttpSession>(std::move(s), hub)->start();
            accept();
        });
    }

    void stop() {
        asio::post(io, [this] {
            if (stopping.exchange(true))
                return;
            beast::error_code ignored;
            acceptor.close(ignored);
            signals.cancel(ignored);
            hub->missions.stop_all();
            hub->connections.close_all();
            shutdown_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
            wait_for_connections();
        });
    }

    // Every 20 ms until the WebSockets have closed or the deadline has passed; then the rest
    // (idle keep-alive HTTP connections, clients that never answer the close) are dropped.
    void wait_for_connections() {
        if (hub->connections.size() == 0 || std::chrono::steady_clock::now() > shutdown_deadline) {
            io.stop();
            return;
        }
        shutdown_timer.expires_after(std::chrono::milliseconds(20));
        shutdown_timer.async_wait([this](beast::error_code) { wait_for_connections(); });
    }

    asio::io_context io;
    tcp::acceptor acceptor;
    asio::signal_set signals;
    asio::steady_timer shutdown_timer;
    std::shared_ptr<Hub> hub;  // sessions share it, so it outlives the last of them
    std::uint16_t bound_port = 0;
    std::atomic<bool> stopping{false};
    std::chrono::steady_clock::time_point shutdown_deadline;
};

HttpServer::HttpServer(ServerOptions options) : impl_(std::make_unique<Impl>(options)) {}

HttpServer::~HttpServer() = default;

std::uint16_t HttpServer::port() const {
    return impl_->bound_port;
}

void HttpServer::run() {
    impl_->signals.async_wait([this](beast::error_code ec, int) {
        if (!ec)
            impl_->stop();
    });
    impl_->accept();
    std::vector<std::thread> helpers;
    for (int i = 1; i < impl_->hub->options.io_threads; ++i)
        helpers.emplace_back([this] { impl_->io.run(); });
    impl_->io.run();
    for (auto& t : helpers)
        t.join();
    impl_->hub->work.stop_and_join();
    // The io and work threads have stopped: nothing else touches the missions now.
    for (const auto& mission : impl_->hub->missions.all())
        mission->end_recording();
}

int HttpServer::sessions_marked_crashed() const {
    return impl_->hub->recorder.stats().sessions_marked_crashed;
}

void HttpServer::stop() {
    impl_->stop();
}

}  // namespace server
