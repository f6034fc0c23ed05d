#pragma once
// What proto's JSON message files share, inside proto only: the enums as their wire names, and
// the one way numbers and text are written, so that C++ and JavaScript write the same bytes.
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "proto/messages.hpp"

namespace proto {

NLOHMANN_JSON_SERIALIZE_ENUM(Role, {{Role::observer, "observer"},
                                    {Role::operator_, "operator"},
                                    {Role::replay, "replay"}})
NLOHMANN_JSON_SERIALIZE_ENUM(MissionVerb, {{MissionVerb::pause, "pause"},
                                           {MissionVerb::resume, "resume"},
                                           {MissionVerb::reset, "reset"}})
NLOHMANN_JSON_SERIALIZE_ENUM(ReplayVerb, {{ReplayVerb::play, "play"},
                                          {ReplayVerb::pause, "pause"},
                                          {ReplayVerb::seek, "seek"},
                                          {ReplayVerb::speed, "speed"},
                                          {ReplayVerb::step, "step"}})

inline constexpr double kMaxSafeInteger = 9007199254740991.0;  // 2^53 - 1

// Integral values as JSON integers, so that C++ and JavaScript write the same text.
inline nlohmann::json number(double v) {
    if (v == std::trunc(v) && std::abs(v) <= kMaxSafeInteger)
        return static_cast<std::int64_t>(v);
    return v;
}

inline std::string dump(const nlohmann::json& j) {
    return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace proto
