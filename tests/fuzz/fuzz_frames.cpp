// libFuzzer: frame decoding never crashes, and a frame that decodes re-encodes to the same bytes.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "proto/frame.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    const auto result = proto::decode_frame(bytes);
    if (const auto* frame = std::get_if<proto::StateFrame>(&result)) {
        if (proto::encode_frame(*frame) != bytes)
            std::abort();
    }
    return 0;
}
