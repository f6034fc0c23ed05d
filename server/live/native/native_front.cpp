#include "live/native/native_front.hpp"

#include "live/wall_clock.hpp"

namespace server {

std::optional<proto::ClientMessage> pre_dispatch(std::string_view text, bool greeted,
                                                 const NativeFront& front) {
    auto parsed = proto::parse_client_message(text);
    if (auto* error = std::get_if<proto::ParseError>(&parsed)) {
        front.refuse(error->code, error->message, error->ref_seq);
        return std::nullopt;
    }
    auto& message = std::get<proto::ClientMessage>(parsed);
    if (auto* hello = std::get_if<proto::Hello>(&message)) {
        front.hello(*hello, text);
        return std::nullopt;
    }
    if (!greeted) {
        front.refuse(proto::ErrorCode::forbidden, "send hello first", std::nullopt);
        return std::nullopt;
    }
    if (auto* ping = std::get_if<proto::Ping>(&message)) {
        front.reply(make_shared_bytes(proto::make_pong(ping->t, unix_now())));
        return std::nullopt;
    }
    return std::move(message);
}

}  // namespace server
