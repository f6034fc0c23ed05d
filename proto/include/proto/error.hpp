#pragma once
// Error replies of the wire protocol (ARCHITECTURE.md section 4; proto/PROTOCOL.md is the
// reference).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace proto {

// The protocol version this build speaks; `welcome.protocol` carries it.
inline constexpr int kProtocolVersion = 1;

enum class ErrorCode {
    bad_json,      // the text frame is not a JSON object
    unknown_type,  // `type` is missing or names no message
    bad_value,     // a field is missing, of the wrong type or out of range
    forbidden,     // the sender's role may not do this
    rate_limited,  // too many messages in the window
    too_large,     // the message exceeds its size limit
    not_found,     // a mission or session that does not exist
    count          // not a code: how many there are (new codes go above it)
};

inline constexpr std::size_t kErrorCodeCount = static_cast<std::size_t>(ErrorCode::count);

// The code's name on the wire ("bad_json", ...).
std::string error_code_name(ErrorCode code);

// The `error` message: {"type":"error","code":...,"message":...,"ref_seq":...}.
// `ref_seq` is the `seq` of the command the error answers, when there is one.
std::string make_error_message(ErrorCode code, std::string_view message,
                               std::optional<std::int64_t> ref_seq = std::nullopt);

}  // namespace proto
