#include "live/cluster/relayed_foxglove.hpp"

#include <nlohmann/json.hpp>

#include "proto/foxglove_topics.hpp"

namespace server {

using json = nlohmann::json;

namespace {

json optional_json(const auto& value) {
    return value ? json(*value) : json(nullptr);
}

}  // namespace

// The /swarm/metrics message of the sample, with the time exact (the message has seconds).
std::string encode_foxglove_tick(const FoxgloveTick& tick) {
    json head = json::parse(proto::foxglove::metrics_message(tick.sample));
    head["time_ns"] = tick.sample.time_ns;
    return head.dump() + "\n" + tick.points;
}

std::shared_ptr<const FoxgloveTick> decode_foxglove_tick(std::string_view text) {
    const auto newline = text.find('\n');
    if (newline == std::string_view::npos)
        return nullptr;
    const json j = json::parse(text.substr(0, newline), nullptr, false);
    if (!j.is_object())
        return nullptr;
    auto tick = std::make_shared<FoxgloveTick>();
    try {
        auto& s = tick->sample;
        s.tick = j.at("tick").get<std::uint64_t>();
        s.time_ns = j.at("time_ns").get<std::uint64_t>();
        s.mean_mu = j.at("mean_mu").get<double>();
        s.min_mu = j.at("min_mu").get<double>();
        s.polarization = j.at("polarization").get<double>();
        s.largest_group_fraction = j.at("largest_group_fraction").get<double>();
        s.largest_group_tick = j.at("largest_group_tick").get<std::uint64_t>();
        s.robot_contacts = j.at("robot_contacts").get<std::uint64_t>();
        s.wall_contacts = j.at("wall_contacts").get<std::uint64_t>();
        if (!j.at("pilot").is_null())
            s.pilot = j.at("pilot").get<std::int64_t>();
        s.paused = j.at("paused").get<bool>();
    } catch (const json::exception&) {
        return nullptr;
    }
    tick->points = std::string(text.substr(newline + 1));
    return tick;
}

std::string encode_foxglove_join(const FoxgloveJoinRequest& request) {
    return json{{"mission", optional_json(request.mission)},
                {"token", optional_json(request.token)}}
        .dump();
}

std::optional<FoxgloveJoinRequest> decode_foxglove_join(std::string_view text) {
    const json j = json::parse(text, nullptr, false);
    if (!j.is_object())
        return std::nullopt;
    const json mission = j.value("mission", json());
    const json token = j.value("token", json());
    if (!(mission.is_null() || mission.is_number_integer()) ||
        !(token.is_null() || token.is_string()))
        return std::nullopt;
    FoxgloveJoinRequest request;
    if (!mission.is_null())
        request.mission = mission.get<std::int64_t>();
    if (!token.is_null())
        request.token = token.get<std::string>();
    return request;
}

std::string encode_foxglove_admission(const FoxgloveAdmission& admission) {
    if (!admission.mission)
        return json{{"status", admission.status}, {"error", admission.error}}.dump();
    const auto& info = admission.mission->info();
    return json{{"status", 200},
                {"operator", admission.operator_role},
                {"mission",
                 {{"id", info.id},
                  {"name", info.name},
                  {"scenario", info.scenario},
                  {"tick_hz", info.tick_hz}}},
                {"scenario_json", admission.mission->scenario().source_json}}
        .dump();
}

RelayedAdmission decode_foxglove_admission(std::string_view text) {
    RelayedAdmission admission;
    const json j = json::parse(text, nullptr, false);
    try {
        admission.status = j.at("status").get<int>();
        if (admission.status != 200) {
            admission.error = j.at("error").get<std::string>();
            return admission;
        }
        admission.operator_role = j.at("operator").get<bool>();
        const json& m = j.at("mission");
        admission.info = {m.at("id").get<std::int64_t>(), m.at("name").get<std::string>(),
                          m.at("scenario").get<std::string>(), m.at("tick_hz").get<double>()};
        admission.scenario_json = j.at("scenario_json").get<std::string>();
    } catch (const json::exception&) {
        admission = {};
        admission.error = "the node's answer does not read";
    }
    return admission;
}

}  // namespace server
