// The Foxglove protocol's messages and the swarm's topics (PROTOCOL.md "Foxglove").
#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>

#include "proto/foxglove_protocol.hpp"
#include "proto/foxglove_topics.hpp"
#include "proto/little_endian.hpp"
#include "sim/simulation.hpp"

namespace fg = proto::foxglove;
using nlohmann::json;

namespace {

std::string decode_base64(const std::string& text) {
    static const std::string digits =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    std::uint32_t bits = 0;
    int count = 0;
    for (char c : text) {
        if (c == '=')
            break;
        bits = bits << 6 | static_cast<std::uint32_t>(digits.find(c));
        count += 6;
        if (count >= 8) {
            count -= 8;
            out += static_cast<char>(bits >> count & 0xff);
        }
    }
    return out;
}

sim::Scenario small_scenario() {
    return sim::parse_scenario(R"({"name":"t","world":{"bounds":[0,0,20,20],
        "walls":[[5,5,5,15]],"obstacles":[{"box":[12,12,2,2]}]},
        "swarm":{"count":7,"spawn":{"box":[1,1,4,4]}},"route":[[2,2,1],[18,18,2]],
        "goal":{"box":[16,16,19,19]}})");
}

}  // namespace

TEST(Foxglove, TheSubprotocolIsChosenFromTheOffer) {
    EXPECT_EQ(fg::choose_subprotocol("foxglove.websocket.v1"), "foxglove.websocket.v1");
    EXPECT_EQ(fg::choose_subprotocol("chat, foxglove.sdk.v1 ,x"), "foxglove.sdk.v1");
    EXPECT_EQ(fg::choose_subprotocol("foxglove.sdk.v1, foxglove.websocket.v1"), "foxglove.sdk.v1");
    EXPECT_FALSE(fg::choose_subprotocol(""));
    EXPECT_FALSE(fg::choose_subprotocol("foxglove.websocket.v2, chat"));
    EXPECT_FALSE(fg::choose_subprotocol("xfoxglove.websocket.v1"));
}

TEST(Foxglove, BinaryMessagesHaveTheSpecsLayout) {
    const std::string data = fg::make_message_data(7, 0x0102030405060708ull, "hi");
    ASSERT_EQ(data.size(), 1u + 4 + 8 + 2);
    EXPECT_EQ(data[0], 0x01);
    EXPECT_EQ(proto::load_le<std::uint32_t>(data.data() + 1), 7u);
    EXPECT_EQ(proto::load_le<std::uint64_t>(data.data() + 5), 0x0102030405060708ull);
    EXPECT_EQ(data.substr(13), "hi");
    const std::string time = fg::make_time(123456789);
    ASSERT_EQ(time.size(), 9u);
    EXPECT_EQ(time[0], 0x02);
    EXPECT_EQ(proto::load_le<std::uint64_t>(time.data() + 1), 123456789u);
}

TEST(Foxglove, ClientMessagesParseAndBadOnesNameTheField) {
    auto parsed = fg::parse_text(R"({"op":"subscribe","subscriptions":[{"id":3,"channelId":1}]})");
    const auto& subscribe = std::get<fg::Subscribe>(std::get<fg::ClientMessage>(parsed));
    ASSERT_EQ(subscribe.subscriptions.size(), 1u);
    EXPECT_EQ(subscribe.subscriptions[0].id, 3u);
    EXPECT_EQ(subscribe.subscriptions[0].channel, 1u);

    parsed = fg::parse_text(
        R"({"op":"advertise","channels":[{"id":2,"topic":"/swarm/command","encoding":"json","schemaName":"m","schema":"{}"}]})");
    const auto& advertise = std::get<fg::ClientAdvertise>(std::get<fg::ClientMessage>(parsed));
    EXPECT_EQ(advertise.channels.at(0).topic, "/swarm/command");

    parsed = fg::parse_binary(std::string("\x01\x02\x00\x00\x00{}", 7));
    const auto& data = std::get<fg::ClientMessageData>(std::get<fg::ClientMessage>(parsed));
    EXPECT_EQ(data.channel, 2u);
    EXPECT_EQ(data.payload, "{}");

    const auto error = [](const fg::ParseResult& r) { return std::get<fg::ParseError>(r).message; };
    EXPECT_EQ(
        error(fg::parse_text(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})")),
        "subscribe.subscriptions[0].id: must be an integer in [0, 4294967295]");
    EXPECT_EQ(error(fg::parse_text(R"({"op":"teleport"})")),
              "message.op: unknown operation \"teleport\"");
    EXPECT_EQ(error(fg::parse_text("{")), "message: not valid JSON");
    EXPECT_EQ(error(fg::parse_binary("\x05")), "binary message: unknown opcode 0x05");
    EXPECT_TRUE(std::holds_alternative<fg::Unsupported>(
        std::get<fg::ClientMessage>(fg::parse_text(R"({"op":"getParameters"})"))));
}

TEST(Foxglove, TheCommandPayloadIsValidatedLikeANativeCommand) {
    const auto teleop = std::get<proto::Command>(
        fg::parse_command_payload(R"({"d_angle_deg":-4.5,"d_zones":0.02})"));
    const auto& command = teleop.command;
    EXPECT_EQ(command.d_angle_deg, -4.5);
    EXPECT_EQ(command.d_zones, 0.02);
    EXPECT_EQ(command.d_speed, 0.0);
    EXPECT_FALSE(teleop.group);
    EXPECT_EQ(
        std::get<proto::Command>(fg::parse_command_payload(R"({"d_angle_deg":3,"group":"a"})"))
            .group,
        "a");
    const auto problem = [](std::string_view p) {
        return std::get<std::string>(fg::parse_command_payload(p));
    };
    EXPECT_EQ(problem(R"({"d_angle_deg":50})"),
              "/swarm/command.d_angle_deg: must be within [-45, 45], got 50");
    EXPECT_NE(problem(R"({"d_angle_deg":1,"turbo":1})").find("turbo"), std::string::npos);
    EXPECT_EQ(problem("[1]"), "/swarm/command: must be a JSON object");
    EXPECT_EQ(problem(R"({"d_angle_deg":1,"group":"Room A"})"),
              "/swarm/command.group: must be 1-32 of a-z, 0-9, '_' and '-'");
}

TEST(Foxglove, TheRobotsCloudHoldsEveryRobotAtFloat32Precision) {
    sim::Simulation simulation(small_scenario());
    simulation.step();
    simulation.set_link(4, false);
    std::string points;
    fg::pack_robot_points(simulation, points);
    ASSERT_EQ(points.size(), 7 * fg::kPointStride);
    const auto ns = fg::time_ns(simulation.tick(), simulation.scenario().dt);
    const json cloud = json::parse(fg::robots_message(points, ns));
    EXPECT_EQ(cloud["frame_id"], "world");
    EXPECT_EQ(cloud["timestamp"]["sec"].get<std::uint64_t>() * 1000000000u +
                  cloud["timestamp"]["nsec"].get<std::uint64_t>(),
              ns);
    const std::string data = decode_base64(cloud["data"].get<std::string>());
    ASSERT_EQ(data, points);
    for (std::size_t i = 0; i < 7; ++i) {
        const char* at = data.data() + i * fg::kPointStride;
        const auto& robot = simulation.robots()[i];
        EXPECT_EQ(proto::load_le<float>(at), static_cast<float>(robot.position.x()));
        EXPECT_EQ(proto::load_le<float>(at + 4), static_cast<float>(robot.position.y()));
        EXPECT_EQ(proto::load_le<float>(at + 8), static_cast<float>(robot.heading));
        EXPECT_EQ(proto::load_le<float>(at + 12), static_cast<float>(simulation.decisions()[i].mu));
        EXPECT_EQ(proto::load_le<float>(at + 16), i == 4 ? 0.0f : 1.0f);
    }
}

TEST(Foxglove, TheWorldDrawsBoundsWallsObstaclesGoalAndRoute) {
    const json scene = json::parse(fg::world_message(small_scenario(), 5));
    std::map<std::string, json> entities;
    for (const auto& e : scene["entities"])
        entities[e["id"]] = e;
    ASSERT_EQ(entities.size(), 4u);
    EXPECT_EQ(entities["walls"]["lines"][0]["type"], 1);  // the bounds, a loop
    EXPECT_EQ(entities["walls"]["lines"][1]["points"].size(), 2u);
    EXPECT_EQ(entities["obstacles"]["lines"][0]["points"].size(), 4u);
    EXPECT_EQ(entities["goal"]["lines"][0]["points"][2]["x"], 19.0);
    EXPECT_EQ(entities["route"]["lines"][0]["points"].size(), 2u);
    for (const auto& channel : fg::file_channels()) {
        const json schema = json::parse(channel.schema, nullptr, false);
        EXPECT_TRUE(schema.is_object() && schema.contains("properties")) << channel.topic;
    }
}
