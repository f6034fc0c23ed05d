#pragma once
// The recorded-session API (/api/sessions...) asked of an edge and answered by a node, over NATS
// request/reply (PROTOCOL.md "Cluster"): a request is {"method", "target"}; a reply is one JSON
// line {"status", "content_type", "download_name"}, a newline, then the body.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "live/api_routes.hpp"

namespace server {

// A NATS message holds 1 MiB by default; a reply's body must leave room for its header.
inline constexpr std::size_t kMaxRelayedBody = 1000 * 1000;

std::string encode_relayed_request(const ApiRequest& request);
std::optional<ApiRequest> decode_relayed_request(std::string_view text);

// A reply whose body (or file) is larger than kMaxRelayedBody becomes a 502 that says so; a
// reply's file is read in and deleted.
std::string encode_relayed_reply(ApiReply reply);
// A reply that does not read is a 502.
ApiReply decode_relayed_reply(std::string_view text);

}  // namespace server
