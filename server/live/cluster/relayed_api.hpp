#pragma once
// The recorded-session API (/api/sessions...) asked of an edge and answered by a node, over NATS
// request/reply (PROTOCOL.md "Cluster"): a request is {"method", "target"}; a reply is one or
// more messages to the request's inbox, the first a JSON line {"status", "content_type",
// "download_name", "parts"}, a newline and the body's first part, each other the body's next part.
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "live/api/api_routes.hpp"

namespace server {

// A NATS message holds 1 MiB by default: a part of the body leaves room for the first line.
inline constexpr std::size_t kRelayedPartBytes = 900 * 1000;
// The most parts a reply may have (1.8 GB of body); a larger answer is a 502 that says so.
inline constexpr std::size_t kMaxRelayedParts = 2000;

std::string encode_relayed_request(const ApiRequest& request);
std::optional<ApiRequest> decode_relayed_request(std::string_view text);

// Hands `reply` to `send` one message at a time, reading a reply's file a part at a time (and
// deleting it after); stops early when `send` returns false (the link is down).
void send_relayed_reply(ApiReply reply, const std::function<bool(std::string_view)>& send);

// Puts a relayed reply together from its messages, in the order they came. A body of one part
// stays in memory; a longer one is written to a file of its own in `spool_dir`, which the reply
// then carries (ApiReply::file), so that neither end holds a large export in memory.
class RelayedReplyReader {
public:
    explicit RelayedReplyReader(std::filesystem::path spool_dir);
    ~RelayedReplyReader();  // removes a file that finish() did not hand over
    RelayedReplyReader(const RelayedReplyReader&) = delete;
    RelayedReplyReader& operator=(const RelayedReplyReader&) = delete;

    // Takes the next message; false once no more are wanted (the reply is whole, or unreadable).
    bool add(std::string_view message);
    // Whether any message came.
    bool started() const { return started_; }
    // The reply; a 502 when it did not read or stopped short of its parts.
    ApiReply finish();

private:
    bool add_first(std::string_view message);
    bool add_part(std::string_view part);

    std::filesystem::path spool_dir_;
    std::filesystem::path spool_path_;
    std::ofstream spool_;
    ApiReply reply_;
    std::size_t expected_ = 0, received_ = 0;
    bool started_ = false;
    std::string problem_;  // why the reply cannot be whole
};

}  // namespace server
