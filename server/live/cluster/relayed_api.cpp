#include "live/cluster/relayed_api.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "live/cluster/cluster_subjects.hpp"

namespace server {

using json = nlohmann::json;

namespace {

ApiReply bad_gateway(const std::string& message) {
    ApiReply reply;
    reply.status = 502;
    reply.body = json{{"error", message}}.dump() + "\n";
    return reply;
}

// Where a reply's body comes from, a part at a time: its string or its file.
class BodySource {
public:
    explicit BodySource(const ApiReply& reply) : reply_(reply) {
        if (reply.file.empty()) {
            size_ = reply.body.size();
            return;
        }
        std::error_code error;
        size_ = std::filesystem::file_size(reply.file, error);
        file_.open(reply.file, std::ios::binary);
        readable_ = !error && file_.is_open();
    }

    bool readable() const { return readable_; }
    std::uint64_t size() const { return size_; }

    std::string next(std::size_t bytes) {
        if (reply_.file.empty()) {
            std::string part = reply_.body.substr(offset_, bytes);
            offset_ += part.size();
            return part;
        }
        std::string part(bytes, '\0');
        file_.read(part.data(), static_cast<std::streamsize>(bytes));
        part.resize(static_cast<std::size_t>(std::max<std::streamsize>(0, file_.gcount())));
        return part;
    }

private:
    const ApiReply& reply_;
    std::ifstream file_;
    std::uint64_t size_ = 0;
    std::size_t offset_ = 0;
    bool readable_ = true;
};

std::size_t parts_of(std::uint64_t size) {
    return std::max<std::size_t>(1, (size + kRelayedPartBytes - 1) / kRelayedPartBytes);
}

void send_parts(const ApiReply& reply, BodySource& body,
                const std::function<bool(std::string_view)>& send) {
    const std::size_t parts = parts_of(body.size());
    std::string message = json{{"status", reply.status},
                               {"content_type", reply.content_type},
                               {"download_name", reply.download_name},
                               {"parts", parts}}
                              .dump() +
                          "\n" + body.next(kRelayedPartBytes);
    for (std::size_t part = 1; send(message) && part < parts; ++part)
        message = body.next(kRelayedPartBytes);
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

void send_relayed_reply(ApiReply reply, const std::function<bool(std::string_view)>& send) {
    {
        BodySource body(reply);
        if (!body.readable()) {
            ApiReply failed = bad_gateway("the node could not read its own answer");
            BodySource text(failed);
            send_parts(failed, text, send);
        } else if (parts_of(body.size()) > kMaxRelayedParts) {
            ApiReply refused = bad_gateway("the answer is larger than the cluster carries (" +
                                           std::to_string(kMaxRelayedParts * kRelayedPartBytes) +
                                           " bytes); ask the node that recorded the session");
            BodySource text(refused);
            send_parts(refused, text, send);
        } else {
            send_parts(reply, body, send);
        }
    }
    std::error_code ignored;
    if (!reply.file.empty())
        std::filesystem::remove(reply.file, ignored);
}

RelayedReplyReader::RelayedReplyReader(std::filesystem::path spool_dir)
    : spool_dir_(std::move(spool_dir)) {}

RelayedReplyReader::~RelayedReplyReader() {
    std::error_code ignored;
    spool_.close();
    if (!spool_path_.empty())
        std::filesystem::remove(spool_path_, ignored);
}

bool RelayedReplyReader::add(std::string_view message) {
    if (!problem_.empty() || (started_ && received_ >= expected_))
        return false;
    if (!started_) {
        started_ = true;
        return add_first(message);
    }
    return add_part(message);
}

bool RelayedReplyReader::add_first(std::string_view message) {
    const auto newline = message.find('\n');
    const json head = newline == std::string_view::npos
                          ? json()
                          : json::parse(message.substr(0, newline), nullptr, false);
    const json parts = head.is_object() ? head.value("parts", json(1)) : json();
    if (!head.is_object() || !head.value("status", json()).is_number_integer() ||
        !head.value("content_type", json()).is_string() ||
        !head.value("download_name", json()).is_string() || !parts.is_number_unsigned() ||
        parts.get<std::size_t>() < 1 || parts.get<std::size_t>() > kMaxRelayedParts) {
        problem_ = "the node's answer does not read";
        return false;
    }
    reply_.status = head["status"];
    reply_.content_type = head["content_type"];
    reply_.download_name = head["download_name"];
    expected_ = parts.get<std::size_t>();
    const std::string_view first = message.substr(newline + 1);
    if (expected_ == 1) {
        reply_.body = std::string(first);
        received_ = 1;
        return false;
    }
    spool_path_ = spool_dir_ / ("swarmpilot-relayed-" + subjects::random_hex());
    spool_.open(spool_path_, std::ios::binary | std::ios::trunc);
    return add_part(first);
}

bool RelayedReplyReader::add_part(std::string_view part) {
    spool_.write(part.data(), static_cast<std::streamsize>(part.size()));
    if (!spool_) {
        problem_ = "the edge could not store the node's answer in " + spool_dir_.string();
        return false;
    }
    return ++received_ < expected_;
}

ApiReply RelayedReplyReader::finish() {
    if (!started_)
        return bad_gateway("the node's answer does not read");
    if (!problem_.empty())
        return bad_gateway(problem_);
    if (received_ < expected_) {
        return bad_gateway("the node's answer stopped after " + std::to_string(received_) + " of " +
                           std::to_string(expected_) + " parts");
    }
    if (!spool_path_.empty()) {
        spool_.close();
        reply_.file = std::exchange(spool_path_, {});
    }
    return std::move(reply_);
}

}  // namespace server
