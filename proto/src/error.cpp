#include "proto/error.hpp"

#include <nlohmann/json.hpp>

namespace proto {

std::string_view error_code_name(ErrorCode code) {
    switch (code) {
        case ErrorCode::bad_json:
            return "bad_json";
        case ErrorCode::unknown_type:
            return "unknown_type";
        case ErrorCode::bad_value:
            return "bad_value";
        case ErrorCode::forbidden:
            return "forbidden";
        case ErrorCode::rate_limited:
            return "rate_limited";
        case ErrorCode::too_large:
            return "too_large";
        case ErrorCode::not_found:
            return "not_found";
    }
    return "bad_value";
}

std::string make_error_message(ErrorCode code, std::string_view message,
                               std::optional<std::int64_t> ref_seq) {
    nlohmann::json j = {
        {"type", "error"}, {"code", error_code_name(code)}, {"message", std::string(message)}};
    if (ref_seq) {
        j["ref_seq"] = *ref_seq;
    }
    // Replace invalid UTF-8 (a message may quote a client's bytes) rather than throw.
    return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace proto
