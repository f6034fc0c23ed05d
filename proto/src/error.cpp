#include "proto/error.hpp"

#include <nlohmann/json.hpp>

namespace proto {

NLOHMANN_JSON_SERIALIZE_ENUM(ErrorCode, {{ErrorCode::bad_json, "bad_json"},
                                         {ErrorCode::unknown_type, "unknown_type"},
                                         {ErrorCode::bad_value, "bad_value"},
                                         {ErrorCode::forbidden, "forbidden"},
                                         {ErrorCode::rate_limited, "rate_limited"},
                                         {ErrorCode::too_large, "too_large"},
                                         {ErrorCode::not_found, "not_found"}})

std::string error_code_name(ErrorCode code) {
    return nlohmann::json(code).get<std::string>();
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
