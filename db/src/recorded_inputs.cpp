#include "db/recorded_inputs.hpp"

#include <nlohmann/json.hpp>

namespace db {

using json = nlohmann::json;

NLOHMANN_JSON_SERIALIZE_ENUM(MissionAction, {{MissionAction::pause, "pause"},
                                             {MissionAction::resume, "resume"},
                                             {MissionAction::reset, "reset"}})

std::string event_kind(MissionAction action) {
    return json(action).get<std::string>();
}

std::string link_change_payload(const LinkChange& change) {
    return json{{"robots", change.robots}, {"up", change.up}, {"by", change.by}}.dump();
}

std::string mission_action_payload(std::int64_t by) {
    return json{{"by", by}}.dump();
}

LinkChange parse_link_change(std::string_view payload) {
    const auto j = json::parse(payload, nullptr, false);
    if (!j.is_object())
        throw RecordingError("links: the payload is not a JSON object");
    const auto robots = j.find("robots");
    if (robots == j.end() || !robots->is_array())
        throw RecordingError("links.robots: missing or not an array");
    const auto up = j.find("up");
    if (up == j.end() || !up->is_boolean())
        throw RecordingError("links.up: missing or not a boolean");
    const auto by = j.find("by");
    if (by == j.end() || !by->is_number_integer())
        throw RecordingError("links.by: missing or not an integer");
    LinkChange change{{}, up->get<bool>(), by->get<std::int64_t>()};
    for (std::size_t k = 0; k < robots->size(); ++k) {
        const auto& robot = (*robots)[k];
        if (!robot.is_number_integer() || robot.get<std::int64_t>() < 0)
            throw RecordingError("links.robots[" + std::to_string(k) + "]: not a robot index");
        change.robots.push_back(robot.get<std::int64_t>());
    }
    return change;
}

sim::LinkConditions parse_link_conditions(std::string_view payload) {
    const auto j = json::parse(payload, nullptr, false);
    if (!j.is_object())
        throw RecordingError("link_conditions: the payload is not a JSON object");
    try {
        sim::JsonFields fields(j, "link_conditions");
        fields.get("by");
        sim::LinkConditions c{sim::read_packet_loss(fields.object("loss")),
                              sim::read_link_delay(fields.object("uplink")),
                              sim::read_link_delay(fields.object("downlink"))};
        fields.finish();
        return c;
    } catch (const sim::JsonFieldError& e) {
        throw RecordingError(e.text());
    }
}

}  // namespace db
