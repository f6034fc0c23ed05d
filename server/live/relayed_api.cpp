#include "live/relayed_api.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace server {

using json = nlohmann::json;

namespace {

ApiReply bad_gateway(const std::string& message) {
    ApiReply reply;
    reply.status = 502;
    reply.body = json{{"error", message}}.dump() + "\n";
    return reply;
}

// The body, from the reply's file when it has one (which is then deleted); nullopt when larger
// than kMaxRelayedBody.
std::optional<std::string> body_of(const ApiReply& reply) {
    if (reply.file.empty())
        return reply.body.size() > kMaxRelayedBody ? std::nullopt : std::optional(reply.body);
    std::error_code ignored;
    const auto size = std::filesystem::file_size(reply.file, ignored);
    std::optional<std::string> body;
    if (!ignored && size <= kMaxRelayedBody) {
        std::ifstream in(reply.file, std::ios::binary);
        std::ostringstream text;
        text << in.rdbuf();
        body = text.str();
    }
    std::filesystem::remove(reply.file, ignored);
    return body;
}

}  // namespace

std::string encode_relayed_request(const ApiRequest& request) {
    return json{{"method", request.method}, {"target", request.target}}.dump();
}

std::optional<ApiRequest> decode_relayed_request(std::string_view text) {
    const json parsed = json::parse(text, nullptr, false);
    if (!parsed.is_object() || !parsed.value("method", json()).is_string() ||
        !parsed.value("target", json()).is_string())
        return std::nullopt;
    ApiRequest request;
    request.method = parsed["method"];
    request.target = parsed["target"];
    return request;
}

std::string encode_relayed_reply(ApiReply reply) {
    auto body = body_of(reply);
    if (!body) {
        reply = bad_gateway("the answer is larger than the cluster carries (" +
                            std::to_string(kMaxRelayedBody) +
                            " bytes); ask the node that recorded the session");
        body = reply.body;
    }
    return json{{"status", reply.status},
                {"content_type", reply.content_type},
                {"download_name", reply.download_name}}
               .dump() +
           "\n" + *body;
}

ApiReply decode_relayed_reply(std::string_view text) {
    const auto newline = text.find('\n');
    if (newline == std::string_view::npos)
        return bad_gateway("the node's answer does not read");
    const json head = json::parse(text.substr(0, newline), nullptr, false);
    if (!head.is_object() || !head.value("status", json()).is_number_integer() ||
        !head.value("content_type", json()).is_string() ||
        !head.value("download_name", json()).is_string())
        return bad_gateway("the node's answer does not read");
    ApiReply reply;
    reply.status = head["status"];
    reply.content_type = head["content_type"];
    reply.download_name = head["download_name"];
    reply.body = std::string(text.substr(newline + 1));
    return reply;
}

}  // namespace server
