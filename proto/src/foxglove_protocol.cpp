#include "proto/foxglove_protocol.hpp"

#include <nlohmann/json.hpp>

#include "proto/little_endian.hpp"
#include "proto/messages.hpp"

namespace proto::foxglove {
namespace {

using nlohmann::json;

struct Failure {
    std::string message;
};

[[noreturn]] void fail(std::string message) {
    throw Failure{std::move(message)};
}

// Fields the protocol defines are read with their types checked; fields it may add later are
// ignored (the Foxglove app and its libraries send a few that swarmpilot has no use for).
const json& field(const json& object, const std::string& key, const std::string& path) {
    const auto it = object.find(key);
    if (it == object.end())
        fail(path + "." + key + ": is required");
    return *it;
}

std::uint32_t id_field(const json& object, const std::string& key, const std::string& path) {
    const json& value = field(object, key, path);
    if (!value.is_number_unsigned() || value.get<std::uint64_t>() > 0xffffffffu)
        fail(path + "." + key + ": must be an integer in [0, 4294967295]");
    return static_cast<std::uint32_t>(value.get<std::uint64_t>());
}

std::string string_field(const json& object, const std::string& key, const std::string& path,
                         std::size_t max_bytes) {
    const json& value = field(object, key, path);
    if (!value.is_string())
        fail(path + "." + key + ": must be a string");
    const auto& s = value.get_ref<const std::string&>();
    if (s.size() > max_bytes)
        fail(path + "." + key + ": longer than " + std::to_string(max_bytes) + " bytes");
    return s;
}

const json& array_field(const json& object, const std::string& key, const std::string& path,
                        std::size_t max_items) {
    const json& value = field(object, key, path);
    if (!value.is_array())
        fail(path + "." + key + ": must be an array");
    if (value.size() > max_items)
        fail(path + "." + key + ": more than " + std::to_string(max_items) + " entries");
    return value;
}

std::vector<std::uint32_t> id_list(const json& object, const std::string& key,
                                   const std::string& path, std::size_t max_items) {
    const json& items = array_field(object, key, path, max_items);
    std::vector<std::uint32_t> ids;
    for (std::size_t i = 0; i < items.size(); ++i) {
        const json& value = items[i];
        if (!value.is_number_unsigned() || value.get<std::uint64_t>() > 0xffffffffu) {
            fail(path + "." + key + "[" + std::to_string(i) +
                 "]: must be an integer in [0, 4294967295]");
        }
        ids.push_back(static_cast<std::uint32_t>(value.get<std::uint64_t>()));
    }
    return ids;
}

const json& entry(const json& items, std::size_t i, const std::string& path) {
    if (!items[i].is_object())
        fail(path + "[" + std::to_string(i) + "]: must be an object");
    return items[i];
}

Subscribe parse_subscribe(const json& j) {
    Subscribe s;
    const json& items = array_field(j, "subscriptions", "subscribe", kMaxSubscriptions);
    for (std::size_t i = 0; i < items.size(); ++i) {
        const std::string path = "subscribe.subscriptions[" + std::to_string(i) + "]";
        const json& e = entry(items, i, "subscribe.subscriptions");
        s.subscriptions.push_back({id_field(e, "id", path), id_field(e, "channelId", path)});
    }
    return s;
}

ClientAdvertise parse_advertise(const json& j) {
    ClientAdvertise a;
    const json& items = array_field(j, "channels", "advertise", kMaxClientChannels);
    for (std::size_t i = 0; i < items.size(); ++i) {
        const std::string path = "advertise.channels[" + std::to_string(i) + "]";
        const json& e = entry(items, i, "advertise.channels");
        a.channels.push_back({id_field(e, "id", path),
                              string_field(e, "topic", path, kMaxTopicBytes),
                              string_field(e, "encoding", path, kMaxTopicBytes),
                              string_field(e, "schemaName", path, kMaxTopicBytes)});
    }
    return a;
}

ClientMessage parse_op(const json& j) {
    if (!j.is_object())
        fail("message: must be a JSON object");
    const std::string op = string_field(j, "op", "message", kMaxTopicBytes);
    if (op == "subscribe")
        return parse_subscribe(j);
    if (op == "unsubscribe")
        return Unsubscribe{id_list(j, "subscriptionIds", "unsubscribe", kMaxSubscriptions)};
    if (op == "advertise")
        return parse_advertise(j);
    if (op == "unadvertise")
        return ClientUnadvertise{id_list(j, "channelIds", "unadvertise", kMaxClientChannels)};
    for (const char* known : {"getParameters", "setParameters", "subscribeParameterUpdates",
                              "unsubscribeParameterUpdates", "subscribeConnectionGraph",
                              "unsubscribeConnectionGraph", "fetchAsset"}) {
        if (op == known)
            return Unsupported{op};
    }
    fail("message.op: unknown operation \"" + op + "\"");
}

std::string with_header(std::uint8_t opcode, std::size_t fields, std::string_view payload) {
    std::string out(1 + fields, '\0');
    out[0] = static_cast<char>(opcode);
    out.append(payload);
    return out;
}

}  // namespace

std::optional<std::string> choose_subprotocol(std::string_view offered) {
    while (!offered.empty()) {
        const auto comma = offered.find(',');
        std::string_view token = offered.substr(0, comma);
        while (!token.empty() && (token.front() == ' ' || token.front() == '\t'))
            token.remove_prefix(1);
        while (!token.empty() && (token.back() == ' ' || token.back() == '\t'))
            token.remove_suffix(1);
        if (token == kSubprotocol || token == kSdkSubprotocol)
            return std::string(token);
        if (comma == std::string_view::npos)
            break;
        offered.remove_prefix(comma + 1);
    }
    return std::nullopt;
}

std::string make_server_info(const ServerInfo& info) {
    json metadata = json::object();
    for (const auto& [key, value] : info.metadata)
        metadata[key] = value;
    return json{{"op", "serverInfo"},
                {"name", info.name},
                {"capabilities", info.capabilities},
                {"supportedEncodings", info.supported_encodings},
                {"metadata", metadata},
                {"sessionId", info.session_id}}
        .dump();
}

std::string make_status(StatusLevel level, std::string_view message) {
    return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump(
        -1, ' ', false, json::error_handler_t::replace);
}

std::string make_advertise(const std::vector<Channel>& channels) {
    json list = json::array();
    for (const auto& c : channels) {
        list.push_back({{"id", c.id},
                        {"topic", c.topic},
                        {"encoding", c.encoding},
                        {"schemaName", c.schema_name},
                        {"schema", c.schema},
                        {"schemaEncoding", c.schema_encoding}});
    }
    return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string make_message_data(std::uint32_t subscription, std::uint64_t log_time_ns,
                              std::string_view payload) {
    std::string out = with_header(0x01, 12, payload);
    store_le(out.data() + 1, subscription);
    store_le(out.data() + 5, log_time_ns);
    return out;
}

std::string make_time(std::uint64_t time_ns) {
    std::string out = with_header(0x02, 8, {});
    store_le(out.data() + 1, time_ns);
    return out;
}

ParseResult parse_text(std::string_view text) noexcept {
    try {
        if (json_nesting_depth(text) > kMaxJsonDepth) {
            return ParseError{"message: nested deeper than " + std::to_string(kMaxJsonDepth) +
                              " levels"};
        }
        const json j = json::parse(text, nullptr, false);
        if (j.is_discarded())
            return ParseError{"message: not valid JSON"};
        return parse_op(j);
    } catch (const Failure& f) {
        return ParseError{f.message};
    } catch (const std::exception& e) {
        return ParseError{std::string("message: ") + e.what()};
    }
}

ParseResult parse_binary(std::string_view bytes) noexcept {
    try {
        if (bytes.empty())
            return ParseError{"binary message: empty"};
        const auto opcode = static_cast<std::uint8_t>(bytes[0]);
        if (opcode == 0x02)
            return Unsupported{"serviceCallRequest"};
        if (opcode != 0x01) {
            return ParseError{"binary message: unknown opcode 0x" +
                              std::string(1, "0123456789abcdef"[opcode >> 4]) +
                              std::string(1, "0123456789abcdef"[opcode & 15])};
        }
        if (bytes.size() < 5)
            return ParseError{"messageData: " + std::to_string(bytes.size()) +
                              " bytes, shorter than its 5-byte header"};
        return ClientMessageData{load_le<std::uint32_t>(bytes.data() + 1),
                                 std::string(bytes.substr(5))};
    } catch (const std::exception& e) {
        return ParseError{std::string("binary message: ") + e.what()};
    }
}

}  // namespace proto::foxglove
