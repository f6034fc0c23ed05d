// libFuzzer: client message parsing never crashes, and whatever parses re-encodes to text that
// parses to the same canonical form. The same bytes go to the Foxglove parsers (as text, as a
// binary message, and as a /swarm/command payload), which must not crash either.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "proto/foxglove_protocol.hpp"
#include "proto/foxglove_topics.hpp"
#include "proto/messages.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const auto result = proto::parse_client_message(text);
    if (const auto* message = std::get_if<proto::ClientMessage>(&result)) {
        const std::string canonical = proto::encode_client_message(*message);
        const auto again = proto::parse_client_message(canonical);
        const auto* back = std::get_if<proto::ClientMessage>(&again);
        if (!back || proto::encode_client_message(*back) != canonical)
            std::abort();
    }
    (void)proto::foxglove::parse_text(text);
    (void)proto::foxglove::parse_binary(text);
    (void)proto::foxglove::parse_command_payload(text);
    return 0;
}
