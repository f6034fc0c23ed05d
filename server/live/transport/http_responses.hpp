#pragma once
// The HTTP responses the server builds: plain text, a static file (with ETag revalidation), and
// an API reply (JSON, or a file the API wrote for this request). Beast's types, so live/ only.
#include <boost/beast/http/message_generator.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/beast/http/verb.hpp>
#include <filesystem>
#include <string>
#include <string_view>

#include "live/api_exchange.hpp"

namespace server {

using Request = boost::beast::http::request<boost::beast::http::string_body>;
using Response = boost::beast::http::response<boost::beast::http::string_body>;

// What a response needs to know of the request it answers.
struct Asked {
    unsigned version = 11;
    bool keep_alive = false;
    boost::beast::http::verb method = boost::beast::http::verb::get;
};

// `body` with no-store caching; a HEAD gets the headers (and the GET's length) alone.
Response text_response(const Asked& asked, boost::beast::http::status status, std::string body,
                       std::string_view type = "text/plain; charset=utf-8");

// A file of the console: 304 when If-None-Match has its tag, 404 when it cannot be opened.
boost::beast::http::message_generator file_response(const Asked& asked, const Request& request,
                                                    const std::filesystem::path& file);

// The reply of an API route as a response; a reply's file is sent and deleted (the open file
// stays readable until it is sent).
boost::beast::http::message_generator api_response(const Asked& asked, const ApiReply& reply);

}  // namespace server
