#include "live/transport/tls_context.hpp"

#include <openssl/ssl.h>

#include <filesystem>
#include <stdexcept>

namespace server {

namespace ssl = boost::asio::ssl;

namespace {

void require_file(const char* option, const std::string& path) {
    if (!std::filesystem::is_regular_file(path))
        throw std::runtime_error(std::string(option) + " " + path + ": no such file");
}

}  // namespace

std::shared_ptr<ssl::context> make_tls_context(const std::string& cert_file,
                                               const std::string& key_file) {
    require_file("--tls-cert", cert_file);
    require_file("--tls-key", key_file);
    auto context = std::make_shared<ssl::context>(ssl::context::tls_server);
    context->set_options(ssl::context::default_workarounds | ssl::context::no_sslv2 |
                         ssl::context::no_sslv3 | ssl::context::no_tlsv1 |
                         ssl::context::no_tlsv1_1 | ssl::context::single_dh_use);
    SSL_CTX_set_min_proto_version(context->native_handle(), TLS1_2_VERSION);
    boost::system::error_code ec;
    context->use_certificate_chain_file(cert_file, ec);
    if (ec)
        throw std::runtime_error("--tls-cert " + cert_file + ": " + ec.message());
    context->use_private_key_file(key_file, ssl::context::pem, ec);
    if (ec)
        throw std::runtime_error("--tls-key " + key_file + ": " + ec.message());
    if (SSL_CTX_check_private_key(context->native_handle()) != 1)
        throw std::runtime_error("--tls-key " + key_file + ": does not match --tls-cert");
    return context;
}

}  // namespace server
