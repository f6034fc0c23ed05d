#include "live/transport/listener.hpp"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <iostream>
#include <stdexcept>

namespace server {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

namespace {

// `host` as an address literal (IPv4, IPv6 with or without brackets) or a name this machine
// resolves, such as localhost; of a name's addresses the first IPv4 one, else the first.
tcp::endpoint endpoint_for(std::string host, std::uint16_t port) {
    const std::string given = host;
    if (host.size() >= 2 && host.front() == '[' && host.back() == ']')
        host = host.substr(1, host.size() - 2);
    boost::system::error_code ec;
    const auto address = asio::ip::make_address(host, ec);
    if (!ec)
        return {address, port};
    asio::io_context io;
    tcp::resolver resolver(io);
    const auto found = resolver.resolve(
        host, std::to_string(port), tcp::resolver::passive | tcp::resolver::numeric_service, ec);
    if (ec || found.empty()) {
        throw std::runtime_error("invalid --host '" + given +
                                 "': neither an IP address nor a name this machine resolves (" +
                                 ec.message() + ")");
    }
    for (const auto& entry : found) {
        if (entry.endpoint().address().is_v4())
            return entry.endpoint();
    }
    return found.begin()->endpoint();
}

}  // namespace

Listener::Listener(asio::io_context& io, const std::string& host, std::uint16_t port)
    : io_(io), strand_(asio::make_strand(io)), acceptor_(strand_), backoff_(strand_) {
    const auto endpoint = endpoint_for(host, port);
    boost::system::error_code ec;
    acceptor_.open(endpoint.protocol());
    acceptor_.set_option(asio::socket_base::reuse_address(true));
    acceptor_.bind(endpoint, ec);
    if (ec)
        throw std::runtime_error("cannot listen on " + host + ":" + std::to_string(port) + ": " +
                                 ec.message());
    acceptor_.listen(asio::socket_base::max_listen_connections);
}

std::uint16_t Listener::port() const {
    return acceptor_.local_endpoint().port();
}

void Listener::start(Handler handler, std::atomic<std::uint64_t>& errors) {
    handler_ = std::move(handler);
    errors_ = &errors;
    asio::post(strand_, [this] { accept(); });
}

void Listener::accept() {
    acceptor_.async_accept(asio::make_strand(io_),
                           [this](boost::system::error_code ec, tcp::socket socket) {
                               if (closed_ || ec == asio::error::operation_aborted)
                                   return;
                               if (ec)
                                   return on_error(ec);
                               if (failures_in_a_row_ > 0) {
                                   std::cerr << "swarmpilot: accepting again after "
                                             << failures_in_a_row_ << " failed accept(s)\n";
                                   failures_in_a_row_ = 0;
                               }
                               handler_(std::move(socket));
                               accept();
                           });
}

void Listener::on_error(const boost::system::error_code& ec) {
    errors_->fetch_add(1, std::memory_order_relaxed);
    if (failures_in_a_row_++ == 0) {
        std::cerr << "swarmpilot: accept failed (" << ec.message() << "); retrying every "
                  << kAcceptBackoff.count() << " ms\n";
    }
    backoff_.expires_after(kAcceptBackoff);
    backoff_.async_wait([this](boost::system::error_code wait_ec) {
        if (!wait_ec && !closed_)
            accept();
    });
}

void Listener::close() {
    asio::post(strand_, [this] {
        closed_ = true;
        boost::system::error_code ignored;
        acceptor_.close(ignored);
        backoff_.cancel();
    });
}

}  // namespace server
