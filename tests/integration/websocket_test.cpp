// The real-time server through its real interfaces: `swarmpilot serve` as a child process on an
// ephemeral loopback port, WebSocket clients (Beast) and plain HTTP.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <thread>

#include "live_server.hpp"
#include "scratch.hpp"
#include "server_process.hpp"

using namespace std::chrono_literals;
using nlohmann::json;
using testing_support::http_get;
using testing_support::http_raw;
using testing_support::ServerProcess;
using testing_support::WsClient;
using testing_support::WsOptions;
using namespace testing_support;

namespace {

double angle_between(double a, double b) {
    return std::remainder(b - a, 2 * std::numbers::pi);
}

}  // namespace

TEST(WebSocket, WelcomeThenFramesAtTheMissionsRate) {
    ServerProcess server(server_args());
    EXPECT_NE(server.output().find("operator: http://127.0.0.1:" + std::to_string(server.port()) +
                                   "/?token=<the token from --operator-token>"),
              std::string::npos)
        << server.output();
    WsClient client(server.port());
    const json welcome = hello_observer(client);
    EXPECT_EQ(welcome["protocol"], 1);
    EXPECT_EQ(welcome["role"], "observer");
    EXPECT_EQ(welcome["mission"]["id"], 1);
    EXPECT_EQ(welcome["mission"]["scenario"], "zigzag");
    EXPECT_EQ(welcome["mission"]["tick_hz"], 30.0);
    EXPECT_TRUE(welcome["pilot"].is_null());

    const auto first = decode(client.read_frame());
    EXPECT_EQ(first.robots.size(), 10u);  // zigzag's swarm.count
    const auto started = std::chrono::steady_clock::now();
    std::uint64_t last = first.tick, frames = 0;
    while (std::chrono::steady_clock::now() - started < 2s) {
        const auto f = decode(client.read_frame());
        EXPECT_GT(f.tick, last);
        EXPECT_EQ(f.robots.size(), 10u);
        EXPECT_GT(f.sent_at, 1.7e9);  // the server's Unix time
        last = f.tick;
        ++frames;
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    // The tick rate is the mission's function (1/dt), not a performance goal: a loose band.
    EXPECT_NEAR(static_cast<double>(frames) / seconds, 30.0, 7.5);
    EXPECT_GE(frames, (last - first.tick) * 99 / 100);  // a reading client misses nothing
}

TEST(WebSocket, ObserversAreForbiddenToSteerAndTheConnectionGoesOn) {
    ServerProcess server(server_args());
    WsClient client(server.port());
    client.send_text(R"({"type":"ping","t":1})");
    EXPECT_EQ(client.read_type("error")["code"], "forbidden");  // before hello
    hello_observer(client);
    client.send_text(R"({"type":"command","seq":5,"d_angle_deg":10})");
    const json error = client.read_type("error");
    EXPECT_EQ(error["code"], "forbidden");
    EXPECT_EQ(error["ref_seq"], 5);
    client.send_text(R"({"type":"take_control"})");
    EXPECT_EQ(client.read_type("error")["code"], "forbidden");
    client.send_text(R"({"type":"mission","action":"pause"})");
    EXPECT_EQ(client.read_type("error")["code"], "forbidden");
    client.send_text(R"({"type":"ping","t":42.5})");
    const json pong = client.read_type("pong");
    EXPECT_EQ(pong["t"], 42.5);
    EXPECT_GT(pong["server_time"].get<double>(), 1.7e9);
    EXPECT_EQ(metric(server.port(), "swarmpilot_messages_rejected_total{reason=\"forbidden\"}"), 4);
    EXPECT_EQ(metric(server.port(), "swarmpilot_clients{protocol=\"native\",role=\"observer\"}"),
              1);
}

// A client guessing the token is slowed: after ten wrong tokens from its address in a minute,
// every token it presents, the right one too, is refused unread for a minute, by every door.
TEST(WebSocket, AnAddressThatGuessesTheTokenIsThrottled) {
    ServerProcess server(server_args());
    for (int k = 0; k < 10; ++k) {
        WsClient guesser(server.port());
        guesser.send_text(R"({"type":"hello","role":"operator","token":"guess-guess-guess-)" +
                          std::to_string(k) + R"("})");
        EXPECT_EQ(guesser.read_type("error")["code"], "forbidden") << k;
    }
    WsClient late(server.port());
    late.send_text(R"({"type":"hello","role":"operator","token":")" + std::string(kTestToken) +
                   R"("})");
    const json throttled = late.read_type("error");
    EXPECT_EQ(throttled["code"], "rate_limited");
    EXPECT_NE(throttled["message"].get<std::string>().find("too many wrong tokens"),
              std::string::npos)
        << throttled.dump();
    EXPECT_EQ(hello_observer(late)["role"], "observer") << "watching needs no token";
    const std::string body = R"({"scenario":"zigzag"})";
    const auto api = http_raw(server.port(),
                              "POST /api/missions HTTP/1.1\r\nHost: x\r\n"
                              "Authorization: Bearer " +
                                  std::string(kTestToken) +
                                  "\r\nContent-Length: " + std::to_string(body.size()) +
                                  "\r\nConnection: close\r\n\r\n" + body);
    EXPECT_EQ(api.status, 429) << api.body;
    EXPECT_EQ(metric(server.port(), "swarmpilot_operator_token_refused_total{via=\"native\"}"), 10);
    EXPECT_EQ(metric(server.port(), "swarmpilot_operator_token_throttled_total{via=\"native\"}"),
              1);
    EXPECT_EQ(metric(server.port(), "swarmpilot_operator_token_throttled_total{via=\"api\"}"), 1);
}

TEST(WebSocket, AWrongTokenIsForbiddenAndHelloCanBeRetried) {
    ServerProcess server(server_args());
    WsClient client(server.port());
    client.send_text(R"({"type":"hello","role":"operator","token":"guess-guess-guess-guess"})");
    const json error = client.read_type("error");
    EXPECT_EQ(error["code"], "forbidden");
    EXPECT_EQ(error["message"].get<std::string>().find(kTestToken), std::string::npos);
    // Counted by the way it came, like a wrong token at a Foxglove upgrade or the API.
    EXPECT_EQ(metric(server.port(), "swarmpilot_operator_token_refused_total{via=\"native\"}"), 1);
    EXPECT_EQ(metric(server.port(), "swarmpilot_operator_token_refused_total{via=\"api\"}"), 0);
    EXPECT_EQ(hello_operator(client, "ana")["role"], "operator");
    client.send_text(R"({"type":"hello","role":"observer"})");
    EXPECT_EQ(client.read_type("error")["code"], "bad_value");  // hello twice
    client.send_text(R"({"type":"hello","mission":99})");
    EXPECT_EQ(client.read_type("error")["code"], "bad_value");
    WsClient other(server.port());
    other.send_text(R"({"type":"hello","mission":99})");
    EXPECT_EQ(other.read_type("error")["code"], "not_found");
    other.send_text(R"({"type":"hello","replay":1})");
    EXPECT_EQ(other.read_type("error")["code"], "not_found");
}

// Sends `count` commands of `d_angle_deg`, one a tick, and returns how far the swarm's mean
// heading turned meanwhile (rad, counter-clockwise positive), from the state frames.
double steer(WsClient& pilot, int& seq, double d_angle_deg, int count) {
    const auto start = decode(pilot.read_frame());
    double turned = 0, previous = start.summary.mean_heading;
    for (int k = 0; k < count; ++k, ++seq) {
        pilot.send_text(R"({"type":"command","seq":)" + std::to_string(seq) + R"(,"d_angle_deg":)" +
                        std::to_string(d_angle_deg) + "}");
        const json ack = pilot.read_type("ack");
        EXPECT_EQ(ack["seq"], seq);
        EXPECT_GT(ack["tick"].get<std::uint64_t>(), start.tick);
        const auto f = decode(pilot.read_frame());
        turned += angle_between(previous, f.summary.mean_heading);
        previous = f.summary.mean_heading;
    }
    return turned;
}

// Ten robots heading east, each in every other's zone of orientation: unsteered, their mean
// heading stays put (0.0 degrees over 30 ticks headless), so any turn is the pilot's. A freshly
// spread open field's mean heading drifts by itself (23.7 degrees in 30 ticks headless).
std::string steering_scenario() {
    const std::string path = testing_support::fresh_temp_dir("steer") + "/steering.json";
    std::ofstream(path) << R"({"name": "steering", "world": {"bounds": [0, 0, 100, 100]},
      "swarm": {"count": 10, "spawn": {"box": [47, 47, 53, 53]}, "heading_deg": 0,
                "speed": 0.5, "zones": {"zor": 0.3, "zoo": 8, "zoa": 10}}})";
    return path;
}

TEST(WebSocket, ThePilotsAngleCommandsTurnTheSwarm) {
    ServerProcess server(server_args({"--scenario", steering_scenario()}));
    WsClient pilot(server.port());
    become_pilot(pilot, "pilot");
    int seq = 0;
    // Left, then right: the turn follows the sign of the command (mu weighs each 8 degrees).
    const double left = steer(pilot, seq, 8, 30);
    const double right = steer(pilot, seq, -8, 30);
    EXPECT_GT(left, 15.0 * std::numbers::pi / 180);
    EXPECT_LT(right, -15.0 * std::numbers::pi / 180);
    EXPECT_EQ(metric(server.port(), "swarmpilot_commands_accepted_total"), 60);
    EXPECT_EQ(metric(server.port(), "swarmpilot_clients{role=\"pilot\"}"), 1);
}

TEST(WebSocket, ControlIsHandedOverAndFreedWhenThePilotLeaves) {
    ServerProcess server(server_args());
    WsClient ana(server.port());
    const auto ana_id = become_pilot(ana, "ana");
    std::optional<WsClient> ben(std::in_place, server.port());
    const json ben_welcome = hello_operator(*ben, "ben");
    EXPECT_EQ(ben_welcome["pilot"], ana_id);
    const auto ben_id = ben_welcome["client_id"].get<std::int64_t>();
    ben->send_text(R"({"type":"take_control"})");
    const json handed = ana.read_type("event");
    EXPECT_EQ(handed["kind"], "take_control");
    EXPECT_EQ(handed["pilot"], ben_id);
    EXPECT_EQ(handed["previous"], ana_id);
    const json presence = await_presence(ana, ben_id);
    EXPECT_EQ(presence["clients"].size(), 2u);
    ana.send_text(R"({"type":"command","seq":1,"d_speed":0.1})");
    EXPECT_EQ(ana.read_type("error")["code"], "forbidden");
    ben->send_text(R"({"type":"command","seq":2,"d_speed":0.1})");
    EXPECT_EQ(ben->read_type("ack")["seq"], 2);

    ben.reset();  // the pilot's connection drops
    const json freed = ana.read_type("event");
    EXPECT_EQ(freed["kind"], "release_control");
    EXPECT_EQ(freed["reason"], "disconnected");
    EXPECT_EQ(await_presence(ana, std::nullopt)["clients"].size(), 1u);
    ana.send_text(R"({"type":"take_control"})");
    await_presence(ana, ana_id);
    ana.send_text(R"({"type":"release_control"})");
    EXPECT_EQ(ana.read_type("event")["reason"], "released");
}

TEST(WebSocket, ThePilotPausesResumesResetsAndCutsLinks) {
    ServerProcess server(server_args({"--scenario", "open_field"}));
    WsClient pilot(server.port());
    const auto me = become_pilot(pilot, "pilot");
    pilot.send_text(R"({"type":"set_links","robots":[3,29],"up":false})");
    EXPECT_EQ(pilot.read_type("event")["kind"], "links");
    pilot.send_text(R"({"type":"set_links","robots":[3,30],"up":false})");
    EXPECT_NE(pilot.read_type("error")["message"].get<std::string>().find("no robot 30"),
              std::string::npos);
    auto f = decode(pilot.read_frame());
    f = decode(pilot.read_frame());  // one applied after the links changed
    EXPECT_TRUE(f.robots[3].flags & proto::robot_flags::link_down);
    EXPECT_TRUE(f.robots[29].flags & proto::robot_flags::link_down);
    EXPECT_FALSE(f.robots[4].flags & proto::robot_flags::link_down);

    pilot.send_text(R"({"type":"mission","action":"pause"})");
    EXPECT_EQ(pilot.read_type("event")["kind"], "pause");
    std::optional<proto::StateFrame> paused;
    while (!paused || !(paused->flags & 1))
        paused = decode(pilot.read_frame());
    EXPECT_FALSE(pilot.read(500ms).has_value());  // no frames while paused
    pilot.send_text(R"({"type":"mission","action":"resume"})");
    EXPECT_EQ(pilot.read_type("event")["kind"], "resume");
    const auto resumed = decode(pilot.read_frame());
    EXPECT_GT(resumed.tick, paused->tick);
    pilot.send_text(R"({"type":"mission","action":"reset"})");
    // The event carries the tick it happened at (PROTOCOL.md), the ended run's, not the new 0.
    const json reset = pilot.read_type("event");
    EXPECT_EQ(reset["kind"], "reset");
    EXPECT_GE(reset["tick"].get<std::uint64_t>(), resumed.tick);
    EXPECT_LT(decode(pilot.read_frame()).tick, 5u);
    const json missions = json::parse(http_get(server.port(), "/api/missions").body);
    EXPECT_EQ(missions[0]["pilot"], me);
}

// A reset ends the recorded session; its event goes out once that session's rows are stored, so
// that an export asked for on the event has every tick up to the event's.
TEST(WebSocket, AResetIsAnnouncedOnceTheEndedSessionIsStored) {
    ServerProcess server(server_args({"--scenario", "open_field"}));
    WsClient pilot(server.port());
    become_pilot(pilot, "pilot");
    // Ten times, since a recorder that commits a moment late still wins the race now and then.
    for (int session = 1; session <= 10; ++session) {
        for (int k = 0; k < 6; ++k)  // ticks 0 to 5 of the session
            pilot.read_frame();
        pilot.send_text(R"({"type":"mission","action":"reset"})");
        json reset;
        do
            reset = pilot.read_type("event");
        while (reset["kind"] != "reset");
        const json ended =
            json::parse(http_get(server.port(), "/api/sessions/" + std::to_string(session)).body);
        EXPECT_EQ(ended.value("end_reason", json()), "reset") << "session " << session;
        EXPECT_EQ(ended.value("last_tick", json()), reset["tick"]) << "session " << session;
        EXPECT_GE(reset["tick"].get<std::uint64_t>(), 5u);
    }
}

TEST(WebSocket, MalformedMessagesGetErrorsAndTheConnectionGoesOn) {
    ServerProcess server(server_args());
    WsClient client(server.port());
    hello_observer(client);
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"not json", "bad_json"},
        {R"([1,2])", "bad_json"},
        {R"({"type":"warp"})", "unknown_type"},
        {R"({"type":"command","seq":1,"d_angle_deg":50})", "bad_value"},
        {R"({"type":"ping","t":1,"extra":2})", "bad_value"},
        {std::string(5000, ' ') + "{}", "too_large"},
    };
    for (const auto& [text, code] : cases) {
        client.send_text(text);
        EXPECT_EQ(client.read_type("error")["code"], code) << text.substr(0, 40);
    }
    client.send_text(R"({"type":"ping","t":7})");
    EXPECT_EQ(client.read_type("pong")["t"], 7);
    EXPECT_NO_THROW(client.read_frame());
}

TEST(WebSocket, OversizeAndBinaryMessagesCloseTheConnection) {
    ServerProcess server(server_args());
    WsClient big(server.port());
    hello_observer(big);
    big.send_text(std::string(70 * 1024, 'x'));
    while (big.read(5s)) {
    }
    EXPECT_EQ(big.close_code(), 1009);
    WsClient binary(server.port());
    hello_observer(binary);
    binary.send_binary("\x01\x02\x03");
    while (binary.read(5s)) {
    }
    EXPECT_EQ(binary.close_code(), 1003);
    WsClient fine(server.port());
    EXPECT_EQ(hello_observer(fine)["role"], "observer");  // the server goes on
}

TEST(WebSocket, ForeignOriginsAreRefused) {
    ServerProcess server(server_args());
    const std::string own = "http://127.0.0.1:" + std::to_string(server.port());
    using testing_support::websocket_upgrade_status;
    EXPECT_EQ(websocket_upgrade_status(server.port(), "http://evil.example"), 403);
    EXPECT_EQ(websocket_upgrade_status(server.port(), "http://127.0.0.1.evil.example:8080"), 403);
    EXPECT_EQ(websocket_upgrade_status(server.port(), "null"), 403);
    EXPECT_EQ(websocket_upgrade_status(server.port(), own), 101);
    EXPECT_EQ(websocket_upgrade_status(server.port(), "http://localhost:3000"), 101);
    EXPECT_THROW(WsClient(server.port(), WsOptions{"http://evil.example", 0}), std::runtime_error);
    EXPECT_EQ(metric(server.port(), "swarmpilot_connections_refused_total{reason=\"origin\"}"), 4);
    const std::string body = R"({"scenario":"open_field"})";
    const auto post =
        http_raw(server.port(),
                 "POST /api/missions HTTP/1.1\r\nHost: x\r\nOrigin: http://evil.example"
                 "\r\nAuthorization: Bearer " +
                     kTestToken + "\r\nContent-Length: " + std::to_string(body.size()) +
                     "\r\nConnection: close\r\n\r\n" + body);
    EXPECT_EQ(post.status, 403);
}

TEST(WebSocket, TooManyClientsGetCloseTryAgainLater) {
    ServerProcess server(server_args({"--max-clients", "2"}));
    WsClient a(server.port()), b(server.port());
    hello_observer(a);
    hello_observer(b);
    WsClient c(server.port());
    while (c.read(5s)) {
    }
    EXPECT_EQ(c.close_code(), 1013);
    EXPECT_EQ(c.close_reason(), "the server is full (--max-clients); retry after 5 s");
    EXPECT_EQ(metric(server.port(), "swarmpilot_connections_refused_total{reason=\"full\"}"), 1);
}

TEST(WebSocket, MoreMessagesThanTheRateAllowsAreRateLimited) {
    ServerProcess server(server_args({"--message-rate", "5"}));
    WsClient client(server.port());
    hello_observer(client);
    for (int i = 0; i < 40; ++i)
        client.send_text(R"({"type":"ping","t":)" + std::to_string(i) + "}");
    int pongs = 0, limited = 0;
    // Frames, presence and events arrive in between on their own: skip them, count answers.
    const auto is_answer = [](const auto& m) {
        if (m->binary)
            return false;
        const std::string type = json::parse(m->data)["type"];
        return type == "pong" || type == "error";
    };
    for (int i = 0; i < 40; ++i) {
        auto m = client.read(2s);
        while (m && !is_answer(m))
            m = client.read(2s);
        ASSERT_TRUE(m) << "every message gets an answer";
        const json j = json::parse(m->data);
        pongs += j["type"] == "pong";
        limited += j["type"] == "error" && j["code"] == "rate_limited";
    }
    EXPECT_GT(limited, 20);  // a burst of 10 (twice the rate) passes, the rest is refused
    EXPECT_GE(pongs, 9);
    EXPECT_EQ(pongs + limited, 40);
}

TEST(WebSocket, SigtermClosesClientsWithGoingAwayAndExitsZero) {
    ServerProcess server(server_args());
    WsClient client(server.port());
    hello_observer(client);
    client.read_frame();
    std::thread stopper([&] {
        const int status = server.stop(SIGTERM);
        EXPECT_TRUE(WIFEXITED(status));
        EXPECT_EQ(WEXITSTATUS(status), 0);
    });
    while (client.read(10s)) {
    }
    stopper.join();
    EXPECT_EQ(client.close_code(), 1001);
    EXPECT_NE(server.output().find("swarmpilot: stopped"), std::string::npos);
}

TEST(WebSocket, AFocusedRobotsTelemetryFollowsEveryFrameUntilCleared) {
    ServerProcess server(server_args());
    WsClient client(server.port());
    hello_observer(client);
    client.send_text(R"({"type":"focus","robot":10})");  // zigzag has robots 0..9
    const json refused = client.read_type("error");
    EXPECT_EQ(refused["code"], "bad_value");
    EXPECT_NE(refused["message"].get<std::string>().find("focus.robot: no robot 10"),
              std::string::npos);

    client.send_text(R"({"type":"focus","robot":3})");
    std::uint64_t last_tick = 0;
    for (int k = 0; k < 10; ++k) {
        const json robot = client.read_type("robot");
        EXPECT_EQ(robot["robot"], 3);
        if (robot["tick"] == 0) {  // nothing decided yet
            EXPECT_TRUE(robot["mu"].is_null());
            continue;
        }
        EXPECT_GE(robot["tick"].get<std::uint64_t>(), last_tick);
        last_tick = robot["tick"].get<std::uint64_t>();
        const double zoa = robot["zones"]["zoa"].get<double>();
        // zigzag: zones 1 / 2 / 6 m at scale 1; d_o and d_n are capped at r_ZOA.
        EXPECT_NEAR(zoa, 6.0 * robot["zone_scale"].get<double>(), 1e-9);
        EXPECT_GT(robot["d_n"].get<double>(), 0.0) << robot.dump();
        EXPECT_LE(robot["d_n"].get<double>(), zoa + 1e-9);
        EXPECT_LE(robot["d_o"].get<double>(), zoa + 1e-9);
        EXPECT_GE(robot["mu"].get<double>(), 0.0);
        EXPECT_LE(robot["mu"].get<double>(), 1.0);
        EXPECT_TRUE(robot["link_up"].get<bool>());
    }
    EXPECT_GT(last_tick, 0u);

    client.send_text(R"({"type":"focus","robot":null})");
    client.send_text(R"({"type":"ping","t":7})");
    client.read_type("pong");  // everything after the pong was sent after the focus ended
    for (int k = 0; k < 5; ++k) {
        const auto message = client.read();
        ASSERT_TRUE(message.has_value());
        ASSERT_TRUE(message->binary || json::parse(message->data)["type"] != "robot")
            << message->data;
    }
}

namespace {

bool inside(const proto::StateFrame& f, std::size_t i, const float rect[4]) {
    return f.x(i) >= rect[0] && f.x(i) <= rect[2] && f.y(i) >= rect[1] && f.y(i) <= rect[3];
}

// The next view frame (frames queued before the view was taken may come first).
proto::StateFrame next_view_frame(WsClient& client, std::string* bytes = nullptr) {
    for (int k = 0; k < 30; ++k) {
        std::string b = client.read_frame();
        auto f = decode(b);
        if (f.view) {
            if (bytes)
                *bytes = std::move(b);
            return f;
        }
    }
    throw std::runtime_error("no view frame in 30 frames");
}

}  // namespace

TEST(WebSocket, AViewGetsTheRobotsInsideItInFullAndTheRestAsADensityGrid) {
    ServerProcess server(server_args({"--scenario", temp_scenario("view", 2000)}));
    WsClient viewer(server.port()), whole(server.port());
    hello_observer(viewer, "viewer");
    hello_observer(whole, "whole");

    // A refused view changes nothing, and the connection goes on.
    viewer.send_text(R"({"type":"view","rect":[30,20,10,40],"pixels":[160,120]})");
    const json refused = viewer.read_type("error");
    EXPECT_EQ(refused["code"], "bad_value");
    EXPECT_NE(refused["message"].get<std::string>().find("view.rect"), std::string::npos);
    EXPECT_FALSE(decode(viewer.read_frame()).view.has_value());

    viewer.send_text(R"({"type":"view","rect":[10,10,25,20],"pixels":[160,120]})");
    std::map<std::uint64_t, proto::StateFrame> whole_frames;
    int compared = 0;
    for (int k = 0; k < 8; ++k) {
        std::string bytes;
        const auto f = next_view_frame(viewer, &bytes);
        const proto::ViewSection& v = *f.view;
        EXPECT_EQ(v.swarm_count, 2000u);
        EXPECT_EQ(v.cols, 20);  // 160 / 8 pixels
        EXPECT_EQ(v.rows, 15);  // 120 / 8
        EXPECT_FLOAT_EQ(v.rect[0], 10);
        EXPECT_FLOAT_EQ(v.rect[3], 20);
        ASSERT_GT(f.robots.size(), 20u);
        std::uint64_t counted = 0;
        for (const std::uint16_t c : v.density)
            counted += c;
        EXPECT_EQ(counted + f.robots.size(), 2000u);
        for (std::size_t i = 0; i < f.robots.size(); ++i)
            ASSERT_TRUE(inside(f, i, v.rect)) << "robot " << v.robot_index[i];
        EXPECT_LT(bytes.size() * 5, 88 + 8 * 2000u);  // a fifth of the whole frame, at most

        // The same tick as the client without a view saw it: the same robots, the same records.
        while (whole_frames.empty() || whole_frames.rbegin()->first < f.tick) {
            auto w = decode(whole.read_frame());
            ASSERT_FALSE(w.view.has_value());
            ASSERT_EQ(w.robots.size(), 2000u);
            whole_frames.emplace(w.tick, std::move(w));
        }
        const auto same = whole_frames.find(f.tick);
        if (same == whole_frames.end())
            continue;  // that tick was skipped for the slower reader
        ++compared;
        const proto::StateFrame& w = same->second;
        std::vector<std::uint32_t> expected;
        for (std::size_t i = 0; i < w.robots.size(); ++i) {
            if (inside(w, i, v.rect))
                expected.push_back(static_cast<std::uint32_t>(i));
        }
        ASSERT_EQ(v.robot_index, expected) << "tick " << f.tick;
        for (std::size_t i = 0; i < f.robots.size(); ++i) {
            EXPECT_EQ(f.robots[i].x, w.robots[v.robot_index[i]].x);
            EXPECT_EQ(f.robots[i].heading, w.robots[v.robot_index[i]].heading);
        }
    }
    EXPECT_GT(compared, 0);

    // A view of the whole world would be no smaller: whole frames. No view: whole frames again.
    const auto whole_frames_follow = [&] {
        int k = 0;
        while (decode(viewer.read_frame()).view && ++k < 30) {
        }
        for (int n = 0; n < 3; ++n) {
            const auto f = decode(viewer.read_frame());
            EXPECT_FALSE(f.view.has_value());
            EXPECT_EQ(f.robots.size(), 2000u);
        }
    };
    viewer.send_text(R"({"type":"view","rect":[-10,-10,100,100],"pixels":[160,120]})");
    whole_frames_follow();
    viewer.send_text(R"({"type":"view","rect":[10,10,25,20],"pixels":[160,120]})");
    next_view_frame(viewer);
    viewer.send_text(R"({"type":"view","rect":null})");
    whole_frames_follow();
}

// The link panel over the socket: only the pilot changes the radio, only a mission with a link
// model has one, the change is announced to everyone with the complete conditions and sent to
// whoever joins later, and the frames come late by the downlink.
TEST(WebSocket, ThePilotChangesTheRadiosLossAndLatencyAndEveryoneIsTold) {
    const auto dir = testing_support::scratch_path("radio-scenario");
    std::filesystem::create_directories(dir);
    auto scenario = json::parse(testing_support::read_file(std::string(SWARM_SOURCE_DIR) +
                                                           "/sim/scenarios/open_field.json"));
    scenario["control"]["link"] = {{"base", {30, 30}}, {"downlink", {{"latency_ms", 1000}}}};
    const std::string file = (dir / "radio.json").string();
    std::ofstream(file) << scenario.dump();
    ServerProcess server(server_args({"--scenario", file}));

    WsClient watcher(server.port());
    hello_observer(watcher);
    const json joined = watcher.read_type("event");
    EXPECT_EQ(joined["kind"], "link_conditions");
    EXPECT_EQ(joined["downlink"]["latency_ms"], 1000);
    EXPECT_EQ(joined["loss"], json::parse(R"({"model":"bernoulli","p":0})"));
    // 1 s of downlink at 30 Hz: the frames show the mission 30 ticks ago.
    for (int k = 0; k < 40; ++k)
        watcher.read_frame();
    const auto shown = decode(watcher.read_frame()).tick;
    const auto now = json::parse(http_get(server.port(), "/api/missions").body)[0]["tick"];
    EXPECT_GE(now.get<std::uint64_t>(), shown + 28);
    // The focused robot's telemetry comes back with the frames, as late, not from the present.
    watcher.send_text(R"({"type":"focus","robot":3})");
    const json telemetry = watcher.read_type("robot");
    const auto now_then = json::parse(http_get(server.port(), "/api/missions").body)[0]["tick"];
    EXPECT_GE(now_then.get<std::uint64_t>(), telemetry["tick"].get<std::uint64_t>() + 28);
    EXPECT_GT(telemetry["tick"].get<std::uint64_t>(), shown);  // a picture taken after the focus
    watcher.send_text(R"({"type":"focus","robot":null})");

    watcher.send_text(R"({"type":"set_link_conditions","loss":{"model":"bernoulli","p":0.5}})");
    EXPECT_EQ(watcher.read_type("error")["code"], "forbidden");

    WsClient pilot(server.port());
    const auto me = become_pilot(pilot, "pilot");
    pilot.send_text(R"({"type":"set_link_conditions","uplink":{"latency_ms":250,"jitter_ms":50}})");
    json told;
    do
        told = watcher.read_type("event");
    while (told["kind"] != "link_conditions");
    EXPECT_EQ(told["by"], me);
    EXPECT_EQ(told["uplink"], json::parse(R"({"latency_ms":250,"jitter_ms":50})"));
    EXPECT_EQ(told["downlink"]["latency_ms"], 1000);  // what it did not name stays
    pilot.send_text(R"({"type":"set_link_conditions","loss":{"model":"bernoulli","p":3}})");
    EXPECT_EQ(pilot.read_type("error")["message"],
              "set_link_conditions.loss.p: must be in [0, 1], got 3");

    WsClient late(server.port());
    hello_observer(late, "late");
    const json late_told = late.read_type("event");
    EXPECT_EQ(late_told["kind"], "link_conditions");
    EXPECT_EQ(late_told["uplink"]["latency_ms"], 250);

    ServerProcess plain(server_args({"--scenario", "open_field"}));
    WsClient other(plain.port());
    become_pilot(other, "pilot");
    other.send_text(R"({"type":"set_link_conditions","loss":{"model":"bernoulli","p":0.5}})");
    EXPECT_EQ(other.read_type("error")["message"],
              "set_link_conditions: this mission's scenario has no link model (control.link)");
    EXPECT_TRUE(decode(other.read_frame()).tick > 0);  // and the mission goes on
}

// Click-to-go's intent over the socket: only the pilot says where it steers, only to a point of
// the world; everyone is told, and the session records it for the review.
TEST(WebSocket, ThePilotsGoToTargetIsAnnouncedAndRecorded) {
    ServerProcess server(server_args({"--scenario", "open_field"}));
    WsClient watcher(server.port());
    hello_observer(watcher);
    watcher.send_text(R"({"type":"go_to","target":[20,30]})");
    EXPECT_EQ(watcher.read_type("error")["code"], "forbidden");

    WsClient pilot(server.port());
    const auto me = become_pilot(pilot, "pilot");
    pilot.send_text(R"({"type":"go_to","target":[70,30]})");
    const json refused = pilot.read_type("error");
    EXPECT_EQ(refused["code"], "bad_value");
    EXPECT_EQ(refused["message"], "go_to.target: must lie inside the world");
    pilot.send_text(R"({"type":"go_to","target":[20,30.5]})");
    pilot.send_text(R"({"type":"go_to","target":null,"reason":"cancelled"})");
    json told;
    do
        told = watcher.read_type("event");
    while (told["kind"] != "go_to");
    EXPECT_EQ(told["by"], me);
    EXPECT_EQ(told["target"], json::parse("[20,30.5]"));
    const json ended = watcher.read_type("event");
    EXPECT_EQ(ended["kind"], "go_to");
    EXPECT_TRUE(ended["target"].is_null());
    EXPECT_EQ(ended["reason"], "cancelled");

    // The recorder writes in batches: the two events are stored within a few seconds.
    json recorded = json::array();
    for (int k = 0; k < 50 && recorded.size() < 2; ++k) {
        recorded = json::array();
        const json session = json::parse(http_get(server.port(), "/api/sessions/1").body);
        for (const json& e : session.value("events", json::array()))
            if (e["kind"] == "go_to")
                recorded.push_back(e["payload"]);
        if (recorded.size() < 2)
            std::this_thread::sleep_for(100ms);
    }
    ASSERT_EQ(recorded.size(), 2u);
    EXPECT_EQ(recorded[0]["target"], json::parse("[20,30.5]"));
    EXPECT_EQ(recorded[1]["reason"], "cancelled");
    EXPECT_TRUE(decode(pilot.read_frame()).tick > 0);  // and the mission goes on
}
