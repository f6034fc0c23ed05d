#include "proto/messages.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

using proto::ErrorCode;

namespace {

proto::ParseError error_of(const std::string& text) {
    const auto r = proto::parse_client_message(text);
    if (const auto* e = std::get_if<proto::ParseError>(&r))
        return *e;
    return {ErrorCode::bad_json, "(accepted)", std::nullopt};
}

proto::ClientMessage ok(const std::string& text) {
    auto r = proto::parse_client_message(text);
    EXPECT_TRUE(std::holds_alternative<proto::ClientMessage>(r))
        << text << ": " << error_of(text).message;
    return std::holds_alternative<proto::ClientMessage>(r) ? std::get<proto::ClientMessage>(r)
                                                           : proto::ClientMessage{proto::Ping{}};
}

}  // namespace

TEST(Messages, EveryClientMessageRoundTrips) {
    const std::vector<proto::ClientMessage> messages = {
        proto::Hello{proto::Role::observer, std::nullopt, "Ana", std::nullopt, std::nullopt,
                     std::nullopt},
        proto::Hello{proto::Role::operator_, "tok", std::nullopt, 2, std::nullopt, std::nullopt},
        proto::Hello{proto::Role::replay, std::nullopt, std::nullopt, std::nullopt, 9,
                     std::nullopt},
        proto::Hello{proto::Role::observer, std::nullopt, std::nullopt, 1, std::nullopt, "b-2"},
        proto::Hello{proto::Role::replay, std::nullopt, std::nullopt, std::nullopt, 4, "b-2"},
        proto::Command{7, {0.02, -0.05, -3.5}, std::nullopt},
        proto::Command{8, {0, 0, 12}, "room-a"},
        proto::TakeControl{},
        proto::ReleaseControl{},
        proto::SetLinks{{1, 2, 3}, true},
        proto::GoTo{std::array<double, 2>{12.5, -3}, std::nullopt},
        proto::GoTo{std::nullopt, "cancelled"},
        proto::MissionAction{proto::MissionVerb::resume},
        proto::ReplayControl{proto::ReplayVerb::seek, 42, std::nullopt, std::nullopt},
        proto::ReplayControl{proto::ReplayVerb::speed, std::nullopt, 16.0, std::nullopt},
        proto::ReplayControl{proto::ReplayVerb::step, std::nullopt, std::nullopt, -3},
        proto::Ping{99.25},
        proto::Focus{12},
        proto::Focus{std::nullopt},
    };
    for (const auto& m : messages) {
        const std::string text = proto::encode_client_message(m);
        const auto back = ok(text);
        EXPECT_EQ(back.index(), m.index()) << text;
        EXPECT_EQ(proto::encode_client_message(back), text);
    }
    EXPECT_EQ(std::get<proto::Hello>(ok(R"({"type":"hello","replay":7})")).role,
              proto::Role::replay);
    const auto c = std::get<proto::Command>(ok(R"({"type":"command","seq":3,"d_angle_deg":-7})"));
    EXPECT_EQ(c.seq, 3);
    EXPECT_EQ(c.command.d_angle_deg, -7);
    EXPECT_EQ(c.command.d_speed, 0);
}

TEST(Messages, MalformedInputsGetTheirDocumentedErrors) {
    struct Case {
        std::string text;
        ErrorCode code;
        std::string message;
    };
    const std::string deep = std::string(9, '[') + std::string(9, ']');
    const std::vector<Case> cases = {
        {"", ErrorCode::bad_json, "not valid JSON"},
        {"{", ErrorCode::bad_json, "not valid JSON"},
        {"{\"type\": \"ping\", \"t\": NaN}", ErrorCode::bad_json, "not valid JSON"},
        {"{\"type\": \"ping\", \"t\": Infinity}", ErrorCode::bad_json, "not valid JSON"},
        {"{\"type\": \"ping\", \"t\": 1}}", ErrorCode::bad_json, "not valid JSON"},
        {"{\"type\": \"hello\", \"name\": \"\xff\xfe\"}", ErrorCode::bad_json, "not valid JSON"},
        {"[]", ErrorCode::bad_json, "must be a JSON object"},
        {"42", ErrorCode::bad_json, "must be a JSON object"},
        {"\"ping\"", ErrorCode::bad_json, "must be a JSON object"},
        {"null", ErrorCode::bad_json, "must be a JSON object"},
        {"{\"type\": \"ping\", \"t\": " + deep + "}", ErrorCode::bad_json,
         "nested deeper than 8 levels"},
        {"{\"a\": {\"b\": {\"c\": {\"d\": {\"e\": {\"f\": {\"g\": {\"h\": {}}}}}}}}}",
         ErrorCode::bad_json, "nested deeper than 8 levels"},
        {std::string(5000, ' '), ErrorCode::too_large, "message is 5000 bytes; the limit is 4096"},
        {"{}", ErrorCode::unknown_type, "type: is required"},
        {"{\"type\": 3}", ErrorCode::unknown_type, "type: must be a string"},
        {"{\"type\": null}", ErrorCode::unknown_type, "type: must be a string"},
        {"{\"type\": \"teleport\"}", ErrorCode::unknown_type, "unknown type \"teleport\""},
        {"{\"type\": \"Command\"}", ErrorCode::unknown_type, "unknown type \"Command\""},
        {"{\"type\": \"command\"}", ErrorCode::bad_value, "command.seq: is required"},
        {"{\"type\": \"command\", \"seq\": \"1\"}", ErrorCode::bad_value,
         "command.seq: must be an integer"},
        {"{\"type\": \"command\", \"seq\": 1.5}", ErrorCode::bad_value,
         "command.seq: must be an integer"},
        {"{\"type\": \"command\", \"seq\": -1}", ErrorCode::bad_value, "command.seq: must be >= 0"},
        {"{\"type\": \"command\", \"seq\": 1, \"group\": \"Room A\"}", ErrorCode::bad_value,
         "command.group: must be 1-32 of a-z, 0-9, '_' and '-'"},
        {"{\"type\": \"command\", \"seq\": 1, \"group\": 3}", ErrorCode::bad_value,
         "command.group: must be a string"},
        {"{\"type\": \"command\", \"seq\": 1e30}", ErrorCode::bad_value,
         "command.seq: must be an integer"},
        {"{\"type\": \"command\", \"seq\": 1, \"d_speed\": \"fast\"}", ErrorCode::bad_value,
         "command.d_speed: must be a number"},
        {"{\"type\": \"command\", \"seq\": 1, \"d_speed\": 1e999}", ErrorCode::bad_json,
         "not valid JSON"},
        {"{\"type\": \"command\", \"seq\": 1, \"d_speed\": 1}", ErrorCode::bad_value,
         "command.d_speed: must be within (-1, 1), got 1"},
        {"{\"type\": \"command\", \"seq\": 1, \"d_zones\": -2}", ErrorCode::bad_value,
         "command.d_zones: must be within (-1, 1), got -2"},
        {"{\"type\": \"command\", \"seq\": 1, \"d_angle_deg\": 50}", ErrorCode::bad_value,
         "command.d_angle_deg: must be within [-45, 45], got 50"},
        {"{\"type\": \"command\", \"seq\": 1, \"d_angle_deg\": null}", ErrorCode::bad_value,
         "command.d_angle_deg: must be a number"},
        {"{\"type\": \"command\", \"seq\": 1, \"d_angel_deg\": 5}", ErrorCode::bad_value,
         "command.d_angel_deg: unknown field"},
        {"{\"type\": \"hello\", \"role\": \"admin\"}", ErrorCode::bad_value,
         "hello.role: must be one of observer, operator"},
        {"{\"type\": \"hello\", \"role\": \"operator\"}", ErrorCode::bad_value,
         "hello.token: is required for the operator role"},
        {"{\"type\": \"hello\", \"name\": \"" + std::string(65, 'n') + "\"}", ErrorCode::bad_value,
         "hello.name: longer than 64 bytes"},
        {"{\"type\": \"hello\", \"role\": \"operator\", \"token\": \"" + std::string(129, 't') +
             "\"}",
         ErrorCode::bad_value, "hello.token: longer than 128 bytes"},
        {"{\"type\": \"hello\", \"node\": 5}", ErrorCode::bad_value,
         "hello.node: must be a string"},
        {"{\"type\": \"hello\", \"mission\": 0}", ErrorCode::bad_value,
         "hello.mission: must be >= 1"},
        {"{\"type\": \"hello\", \"replay\": \"x\"}", ErrorCode::bad_value,
         "hello.replay: must be an integer"},
        {"{\"type\": \"hello\", \"replay\": 3, \"role\": \"observer\"}", ErrorCode::bad_value,
         "hello.role: unknown field"},
        {"{\"type\": \"take_control\", \"now\": true}", ErrorCode::bad_value,
         "take_control.now: unknown field"},
        {"{\"type\": \"set_link_conditions\"}", ErrorCode::bad_value,
         "set_link_conditions: name loss, uplink or downlink"},
        {"{\"type\": \"set_link_conditions\", \"loss\": {\"model\": \"lossy\"}}",
         ErrorCode::bad_value,
         "set_link_conditions.loss.model: must be \"bernoulli\" or \"gilbert_elliott\", got "
         "\"lossy\""},
        {"{\"type\": \"set_link_conditions\", \"loss\": {\"model\": \"bernoulli\", \"p\": 2}}",
         ErrorCode::bad_value, "set_link_conditions.loss.p: must be in [0, 1], got 2"},
        {"{\"type\": \"set_link_conditions\", \"uplink\": {\"latency_ms\": 70000}}",
         ErrorCode::bad_value,
         "set_link_conditions.uplink.latency_ms: must be in [0, 60000], got 70000"},
        {"{\"type\": \"set_link_conditions\", \"downlink\": {\"lag\": 1}}", ErrorCode::bad_value,
         "set_link_conditions.downlink.lag: unknown field"},
        {"{\"type\": \"go_to\"}", ErrorCode::bad_value, "go_to.target: is required"},
        {"{\"type\": \"go_to\", \"target\": [1, \"2\"]}", ErrorCode::bad_value,
         "go_to.target: must be [x, y] in m, or null"},
        {"{\"type\": \"go_to\", \"target\": [1, 2, 3]}", ErrorCode::bad_value,
         "go_to.target: must be [x, y] in m, or null"},
        {"{\"type\": \"go_to\", \"target\": null, \"reason\": \"bored\"}", ErrorCode::bad_value,
         "go_to.reason: must be \"arrived\" or \"cancelled\""},
        {"{\"type\": \"go_to\", \"target\": [1, 2], \"reason\": \"arrived\"}", ErrorCode::bad_value,
         "go_to.reason: only when the target is null"},
        {"{\"type\": \"go_to\", \"target\": null, \"speed\": 1}", ErrorCode::bad_value,
         "go_to.speed: unknown field"},
        {"{\"type\": \"set_links\", \"up\": true}", ErrorCode::bad_value,
         "set_links.robots: is required"},
        {"{\"type\": \"set_links\", \"robots\": 3, \"up\": true}", ErrorCode::bad_value,
         "set_links.robots: must be an array"},
        {"{\"type\": \"set_links\", \"robots\": [1, -2], \"up\": true}", ErrorCode::bad_value,
         "set_links.robots[1]: must be a robot index"},
        {"{\"type\": \"set_links\", \"robots\": [1], \"up\": 1}", ErrorCode::bad_value,
         "set_links.up: must be true or false"},
        {"{\"type\": \"mission\", \"action\": \"explode\"}", ErrorCode::bad_value,
         "mission.action: must be one of pause, resume, reset"},
        {"{\"type\": \"mission\"}", ErrorCode::bad_value, "mission.action: is required"},
        {"{\"type\": \"replay\", \"action\": \"seek\"}", ErrorCode::bad_value,
         "replay.tick: is required"},
        {"{\"type\": \"replay\", \"action\": \"speed\", \"speed\": 32}", ErrorCode::bad_value,
         "replay.speed: must be within [0.25, 16]"},
        {"{\"type\": \"replay\", \"action\": \"play\", \"tick\": 3}", ErrorCode::bad_value,
         "replay.tick: unknown field"},
        {"{\"type\": \"ping\"}", ErrorCode::bad_value, "ping.t: is required"},
        {"{\"type\": \"ping\", \"t\": \"now\"}", ErrorCode::bad_value, "ping.t: must be a number"},
        {"{\"type\": \"focus\"}", ErrorCode::bad_value, "focus.robot: is required"},
        {"{\"type\": \"focus\", \"robot\": -1}", ErrorCode::bad_value, "focus.robot: must be >= 0"},
        {"{\"type\": \"focus\", \"robot\": 1.5}", ErrorCode::bad_value,
         "focus.robot: must be an integer"},
    };
    for (const auto& c : cases) {
        const auto e = error_of(c.text);
        EXPECT_EQ(proto::error_code_name(e.code), proto::error_code_name(c.code))
            << c.text.substr(0, 80);
        EXPECT_EQ(e.message, c.message) << c.text.substr(0, 80);
    }
    EXPECT_GE(cases.size(), 40u);
}

TEST(Messages, CommandErrorsCarryTheirSeq) {
    EXPECT_EQ(error_of(R"({"type":"command","seq":17,"d_angle_deg":90})").ref_seq, 17);
    EXPECT_EQ(error_of(R"({"type":"command","seq":18,"x":1})").ref_seq, 18);
    EXPECT_FALSE(error_of(R"({"type":"command","seq":"a"})").ref_seq);
}

TEST(Messages, ServerMessagesHaveTheirFields) {
    using nlohmann::json;
    const auto w = json::parse(
        proto::make_welcome(4, proto::Role::observer, {1, "default", "zigzag", 30}, std::nullopt));
    EXPECT_EQ(w["type"], "welcome");
    EXPECT_EQ(w["protocol"], proto::kProtocolVersion);
    EXPECT_EQ(w["client_id"], 4);
    EXPECT_EQ(w["mission"]["scenario"], "zigzag");
    EXPECT_TRUE(w["pilot"].is_null());
    EXPECT_EQ(json::parse(proto::make_ack(9, 1234))["tick"], 1234);
    const auto p = json::parse(proto::make_presence(
        {{1, "Ana", proto::Role::operator_}, {2, "", proto::Role::observer}}, 1));
    EXPECT_EQ(p["clients"].size(), 2u);
    EXPECT_EQ(p["pilot"], 1);
    EXPECT_EQ(p["clients"][0]["role"], "operator");
    EXPECT_EQ(p["clients"][1]["role"], "observer");
    EXPECT_EQ(p["count"], 2);
    EXPECT_EQ(w["role"], "observer");
    EXPECT_EQ(proto::role_name(proto::Role::replay), "replay");
    const auto e = json::parse(proto::make_event("links", 50, {{"robots", {1}}, {"up", false}}));
    EXPECT_EQ(e["kind"], "links");
    EXPECT_EQ(e["robots"][0], 1);
    EXPECT_EQ(json::parse(proto::make_pong(5.5, 1.7e9))["t"], 5.5);
}

TEST(Messages, PresenceOfACrowdNamesEveryOperatorAndTheFirstObserversAndCountsAll) {
    std::vector<proto::ClientInfo> crowd;
    for (std::int64_t id = 1; id <= 1000; ++id)
        crowd.push_back({id, "watcher", proto::Role::observer});
    crowd.push_back({1001, "Ana", proto::Role::operator_});
    const auto p = nlohmann::json::parse(proto::make_presence(crowd, 1001));
    EXPECT_EQ(p["count"], 1001);
    ASSERT_EQ(p["clients"].size(), proto::kPresenceObserversNamed + 1);
    EXPECT_EQ(p["clients"][0]["id"], 1);
    EXPECT_EQ(p["clients"][proto::kPresenceObserversNamed - 1]["id"], 64);
    EXPECT_EQ(p["clients"].back()["name"], "Ana");
    EXPECT_EQ(p["pilot"], 1001);
}
