#include "ws_client.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <stdexcept>

namespace testing_support {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

struct WsClient::Impl {
    asio::io_context io;
    websocket::stream<tcp::socket> ws{io};
    beast::flat_buffer buffer;
    bool reading = false;
    bool read_done = false;
    beast::error_code read_error;
    bool open = true;
    std::string subprotocol;  // the one the server answered with
};

WsClient::WsClient(std::uint16_t port, WsOptions options) : impl_(std::make_unique<Impl>()) {
    auto& socket = impl_->ws.next_layer();
    socket.open(tcp::v4());
    if (options.receive_buffer > 0)
        socket.set_option(asio::socket_base::receive_buffer_size(options.receive_buffer));
    socket.connect({asio::ip::make_address("127.0.0.1"), port});
    impl_->ws.set_option(websocket::stream_base::decorator(
        [origin = options.origin, offer = options.subprotocols](websocket::request_type& request) {
            if (!origin.empty())
                request.set(beast::http::field::origin, origin);
            if (!offer.empty())
                request.set(beast::http::field::sec_websocket_protocol, offer);
        }));
    beast::error_code ec;
    websocket::response_type response;
    impl_->ws.handshake(response, "127.0.0.1:" + std::to_string(port), options.target, ec);
    if (ec)
        throw std::runtime_error("websocket handshake: " + ec.message());
    impl_->subprotocol = std::string(response[beast::http::field::sec_websocket_protocol]);
}

const std::string& WsClient::subprotocol() const {
    return impl_->subprotocol;
}

WsClient::~WsClient() {
    beast::error_code ignored;
    impl_->ws.next_layer().close(ignored);
}

void WsClient::send_text(const std::string& text) {
    impl_->ws.text(true);
    impl_->ws.write(asio::buffer(text));
}

void WsClient::send_binary(const std::string& bytes) {
    impl_->ws.binary(true);
    impl_->ws.write(asio::buffer(bytes));
}

std::optional<WsMessage> WsClient::read(std::chrono::milliseconds timeout) {
    Impl& s = *impl_;
    if (!s.open)
        return std::nullopt;
    if (!s.reading) {
        s.reading = true;
        s.read_done = false;
        s.ws.async_read(s.buffer, [&s](beast::error_code ec, std::size_t) {
            s.read_done = true;
            s.read_error = ec;
        });
    }
    // A read that times out stays pending and completes in a later call: cancelling a
    // websocket read would break the stream.
    s.io.restart();
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!s.read_done && std::chrono::steady_clock::now() < deadline)
        s.io.run_one_until(deadline);
    if (!s.read_done)
        return std::nullopt;
    s.reading = false;
    if (s.read_error) {
        s.open = false;
        return std::nullopt;
    }
    WsMessage message{s.ws.got_binary(), beast::buffers_to_string(s.buffer.data())};
    s.buffer.consume(s.buffer.size());
    return message;
}

std::optional<WsMessage> WsClient::read_until(const std::function<bool(const WsMessage&)>& wanted,
                                              std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
            deadline - std::chrono::steady_clock::now());
        auto message = read(left);
        if (!message)
            return std::nullopt;
        if (wanted(*message))
            return message;
    }
    return std::nullopt;
}

nlohmann::json WsClient::read_type(const std::string& type, std::chrono::milliseconds timeout) {
    nlohmann::json found;
    const auto match = [&](const WsMessage& m) {
        if (m.binary)
            return false;
        found = nlohmann::json::parse(m.data);
        return found.value("type", "") == type;
    };
    if (!read_until(match, timeout))
        throw std::runtime_error("no '" + type + "' message within the timeout");
    return found;
}

std::string WsClient::read_frame(std::chrono::milliseconds timeout) {
    auto frame = read_until([](const WsMessage& m) { return m.binary; }, timeout);
    if (!frame)
        throw std::runtime_error("no state frame within the timeout");
    return frame->data;
}

std::optional<int> WsClient::close_code() const {
    if (impl_->open)
        return std::nullopt;
    return static_cast<int>(impl_->ws.reason().code);
}

std::string WsClient::close_reason() const {
    return impl_->open ? std::string() : std::string(impl_->ws.reason().reason.c_str());
}

bool WsClient::is_open() const {
    return impl_->open;
}

void WsClient::close() {
    beast::error_code ignored;
    impl_->ws.close(websocket::close_code::normal, ignored);
    impl_->open = false;
}

int websocket_upgrade_status(std::uint16_t port, const std::string& origin,
                             const std::string& key) {
    std::string request = "GET /ws HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                          "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                          "Sec-WebSocket-Version: 13\r\nSec-WebSocket-Key: " +
                          key + "\r\n";
    if (!origin.empty())
        request += "Origin: " + origin + "\r\n";
    request += "\r\n";
    // Only the status line matters; an accepted upgrade keeps the connection open, so read the
    // head of the reply and no further.
    asio::io_context io;
    tcp::socket socket(io);
    socket.connect({asio::ip::make_address("127.0.0.1"), port});
    asio::write(socket, asio::buffer(request));
    beast::flat_buffer buffer;
    beast::http::response_parser<beast::http::empty_body> parser;
    parser.skip(true);  // no body: a 101 has none and a refusal's does not matter
    beast::error_code ec;
    beast::http::read_header(socket, buffer, parser, ec);
    if (ec)
        return 0;
    return static_cast<int>(parser.get().result_int());
}

}  // namespace testing_support
