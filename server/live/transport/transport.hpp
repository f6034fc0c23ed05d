#pragma once
// What a connection runs over: plain TCP, or TLS when the server has a certificate
// (--tls-cert/--tls-key). A connection is one or the other from its first byte to its last, and a
// WebSocket keeps the transport its HTTP connection had. Included by the connection .cpp files
// only (it brings Beast and OpenSSL in).
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/ssl/ssl_stream.hpp>
#include <variant>

namespace server {

using PlainStream = boost::beast::tcp_stream;
using TlsStream = boost::beast::ssl_stream<boost::beast::tcp_stream>;
// A WebSocket's connection once the upgrade request has been read: the socket, or the TLS stream
// whose handshake is done.
using Transport = std::variant<boost::asio::ip::tcp::socket, TlsStream>;

}  // namespace server
