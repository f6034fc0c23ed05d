#pragma once
// The server's TLS settings: TLS 1.2 and newer only, a certificate chain and its private key in
// PEM files (--tls-cert, --tls-key). OpenSSL's default cipher list for those versions.
#include <boost/asio/ssl/context.hpp>
#include <memory>
#include <string>

namespace server {

// Throws std::runtime_error naming the option and the file when one cannot be used.
std::shared_ptr<boost::asio::ssl::context> make_tls_context(const std::string& cert_file,
                                                            const std::string& key_file);

}  // namespace server
