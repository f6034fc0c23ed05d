#include "live/transport/http_responses.hpp"

#include <boost/beast/core/file.hpp>
#include <boost/beast/http/empty_body.hpp>
#include <boost/beast/http/file_body.hpp>

#include "live/transport/static_files.hpp"

namespace server {

namespace beast = boost::beast;
namespace http = beast::http;

namespace {

// The console's pages run only their own scripts and styles, load only their own files, and may
// not be framed by another site (which could trick a pilot into clicking its controls); their
// sockets may reach the other edges of a cluster, whose origins change as edges come and go.
constexpr std::string_view kContentSecurityPolicy =
    "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data:; "
    "connect-src 'self' ws: wss:; object-src 'none'; base-uri 'none'; form-action 'self'; "
    "frame-ancestors 'none'";

// What every response says: who made it, that its type is what it says, what a page of it may
// load and who may frame it, and that a link from it sends no Referer (the console's URL may
// carry the operator token).
template <class Message>
void identify(Message& response) {
    response.set(http::field::server, "swarmpilot");
    response.set("X-Content-Type-Options", "nosniff");
    response.set("Content-Security-Policy", kContentSecurityPolicy);
    response.set("X-Frame-Options", "DENY");
    response.set("Referrer-Policy", "no-referrer");
}

}  // namespace

Response text_response(const Asked& request, http::status status, std::string body,
                       std::string_view type) {
    Response response{status, request.version};
    identify(response);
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
        identify(unchanged);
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
        identify(response);
        response.set(http::field::content_type, content_type_for(file));
        // The console is served from the working tree: revalidate (cheaply, by ETag) every time
        // so that an update shows at once.
        response.set(http::field::cache_control, "no-cache");
        response.set(http::field::etag, tag);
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

namespace {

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
    identify(response);
    response.set(http::field::content_type, reply.content_type);
    response.set(http::field::content_disposition,
                 "attachment; filename=\"" + reply.download_name + "\"");
    response.content_length(size);
    response.keep_alive(asked.keep_alive);
    return response;
}

}  // namespace

http::message_generator api_response(const Asked& asked, const ApiReply& reply) {
    if (!reply.file.empty())
        return file_reply(asked, reply);
    auto response = text_response(asked, static_cast<http::status>(reply.status), reply.body,
                                  reply.content_type);
    if (!reply.allow.empty())
        response.set(http::field::allow, reply.allow);
    return response;
}

}  // namespace server
