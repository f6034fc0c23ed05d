// Hostile WebSocket input against a real server: a corpus of malformed, out-of-range, unknown and
// unauthorised messages. Each must get the error or close code PROTOCOL.md documents; where the
// protocol keeps the connection open it must still answer a ping; and none may change the
// mission (its state frame, paused, stays byte for byte) or its recording (no command, no
// event besides joins and leaves).
#include <gtest/gtest.h>

#include <set>
#include <thread>

#include "live_server.hpp"
#include "server_process.hpp"

using namespace std::chrono_literals;
using nlohmann::json;
using namespace testing_support;

namespace {

enum class Who {
    pilot,      // the mission's pilot (an operator that took control)
    operator_,  // an operator that is not the pilot
    observer,
    fresh,  // a new connection that has sent nothing yet
};

struct Hostile {
    std::string name;
    std::string text;
    Who who;
    std::string error;  // the expected error code; empty when a close is expected
    int close = 0;      // the expected close code
    bool binary = false;
};

std::string nested(int depth) {
    return R"({"type":"ping","t":)" + std::string(depth, '[') + "1" + std::string(depth, ']') + "}";
}

std::string command(const std::string& fields) {
    return R"({"type":"command","seq":1,)" + fields + "}";
}

std::vector<Hostile> corpus() {
    const std::string big_name(65, 'n');
    const std::string big_token(129, 't');
    std::string many_robots = "[";
    for (int i = 0; i < 3000; ++i)
        many_robots += (i ? ",0" : "0");
    many_robots += "]";
    return {
        // Not JSON, not an object, too deep.
        {"truncated object", "{", Who::pilot, "bad_json"},
        {"plain text", "steer left", Who::pilot, "bad_json"},
        {"trailing comma", R"({"type":"command","seq":1,})", Who::pilot, "bad_json"},
        {"single quotes", "{'type':'ping','t':1}", Who::pilot, "bad_json"},
        {"empty message", "", Who::pilot, "bad_json"},
        {"array", "[1,2,3]", Who::pilot, "bad_json"},
        {"string", R"("ping")", Who::pilot, "bad_json"},
        {"number", "42", Who::pilot, "bad_json"},
        {"null", "null", Who::pilot, "bad_json"},
        {"NaN literal", R"({"type":"ping","t":NaN})", Who::pilot, "bad_json"},
        {"Infinity literal", R"({"type":"ping","t":Infinity})", Who::pilot, "bad_json"},
        {"nesting 9", nested(9), Who::pilot, "bad_json"},
        {"nesting 2000", nested(2000), Who::pilot, "bad_json"},
        {"two objects", R"({"type":"ping","t":1}{"type":"ping","t":2})", Who::pilot, "bad_json"},
        {"comment", R"({"type":"ping","t":1 /* hi */})", Who::pilot, "bad_json"},
        // No type, or one that is not a message.
        {"empty object", "{}", Who::pilot, "unknown_type"},
        {"type number", R"({"type":5})", Who::pilot, "unknown_type"},
        {"type null", R"({"type":null})", Who::pilot, "unknown_type"},
        {"type array", R"({"type":["command"]})", Who::pilot, "unknown_type"},
        {"type empty", R"({"type":""})", Who::pilot, "unknown_type"},
        {"type unknown", R"({"type":"teleport"})", Who::pilot, "unknown_type"},
        {"type case", R"({"type":"COMMAND","seq":1})", Who::pilot, "unknown_type"},
        {"type 3000 chars", R"({"type":")" + std::string(3000, 'x') + R"("})", Who::pilot,
         "unknown_type"},
        // Commands: missing, wrong, out-of-range and extra fields.
        {"command without seq", R"({"type":"command","d_angle_deg":5})", Who::pilot, "bad_value"},
        {"seq negative", R"({"type":"command","seq":-1})", Who::pilot, "bad_value"},
        {"seq string", R"({"type":"command","seq":"1"})", Who::pilot, "bad_value"},
        {"seq fraction", R"({"type":"command","seq":1.5})", Who::pilot, "bad_value"},
        {"seq beyond 2^53", R"({"type":"command","seq":18014398509481984})", Who::pilot,
         "bad_value"},
        {"angle 50", command(R"("d_angle_deg":50)"), Who::pilot, "bad_value"},
        {"angle -45.0001", command(R"("d_angle_deg":-45.0001)"), Who::pilot, "bad_value"},
        {"angle string", command(R"("d_angle_deg":"10")"), Who::pilot, "bad_value"},
        {"angle null", command(R"("d_angle_deg":null)"), Who::pilot, "bad_value"},
        {"angle true", command(R"("d_angle_deg":true)"), Who::pilot, "bad_value"},
        {"angle object", command(R"("d_angle_deg":{"v":1})"), Who::pilot, "bad_value"},
        {"speed 1", command(R"("d_speed":1)"), Who::pilot, "bad_value"},
        {"speed -1", command(R"("d_speed":-1)"), Who::pilot, "bad_value"},
        {"speed 1e308", command(R"("d_speed":1e308)"), Who::pilot, "bad_value"},
        {"speed 1e999 (overflows)", command(R"("d_speed":1e999)"), Who::pilot, "bad_json"},
        {"zones rounding to 1", command(R"("d_zones":0.99999999999999999999)"), Who::pilot,
         "bad_value"},
        {"zones array", command(R"("d_zones":[0.1])"), Who::pilot, "bad_value"},
        {"command extra field", command(R"("d_speed":0.1,"boost":true)"), Who::pilot, "bad_value"},
        // Link changes.
        {"links without robots", R"({"type":"set_links","up":false})", Who::pilot, "bad_value"},
        {"links without up", R"({"type":"set_links","robots":[1]})", Who::pilot, "bad_value"},
        {"links robots object", R"({"type":"set_links","robots":{"0":1},"up":false})", Who::pilot,
         "bad_value"},
        {"links negative robot", R"({"type":"set_links","robots":[-1],"up":false})", Who::pilot,
         "bad_value"},
        {"links fraction robot", R"({"type":"set_links","robots":[0.5],"up":false})", Who::pilot,
         "bad_value"},
        {"links robot beyond the swarm", R"({"type":"set_links","robots":[3,10],"up":false})",
         Who::pilot, "bad_value"},
        {"links huge robot", R"({"type":"set_links","robots":[9007199254740991],"up":false})",
         Who::pilot, "bad_value"},
        {"links up string", R"({"type":"set_links","robots":[1],"up":"no"})", Who::pilot,
         "bad_value"},
        {"links over 4 KiB", R"({"type":"set_links","up":false,"robots":)" + many_robots + "}",
         Who::pilot, "too_large"},
        // Mission, replay, focus, ping.
        {"mission action unknown", R"({"type":"mission","action":"explode"})", Who::pilot,
         "bad_value"},
        {"mission without action", R"({"type":"mission"})", Who::pilot, "bad_value"},
        {"mission action number", R"({"type":"mission","action":1})", Who::pilot, "bad_value"},
        {"replay on a live connection", R"({"type":"replay","action":"play"})", Who::pilot,
         "forbidden"},
        {"replay action unknown", R"({"type":"replay","action":"rewind"})", Who::pilot,
         "bad_value"},
        {"replay speed 100", R"({"type":"replay","action":"speed","speed":100})", Who::pilot,
         "bad_value"},
        {"take_control extra field", R"({"type":"take_control","force":true})", Who::pilot,
         "bad_value"},
        {"release_control extra field", R"({"type":"release_control","x":1})", Who::pilot,
         "bad_value"},
        {"focus robot beyond the swarm", R"({"type":"focus","robot":99})", Who::pilot, "bad_value"},
        {"focus robot string", R"({"type":"focus","robot":"3"})", Who::pilot, "bad_value"},
        {"ping without t", R"({"type":"ping"})", Who::pilot, "bad_value"},
        {"ping t string", R"({"type":"ping","t":"now"})", Who::pilot, "bad_value"},
        {"hello twice", R"({"type":"hello","role":"observer"})", Who::pilot, "bad_value"},
        {"text over 4 KiB", R"({"type":"ping","t":1,"pad":")" + std::string(5000, ' ') + R"("})",
         Who::pilot, "too_large"},
        // Not the pilot: observers and other operators may not change the mission.
        {"observer command", command(R"("d_angle_deg":10)"), Who::observer, "forbidden"},
        {"observer links", R"({"type":"set_links","robots":[1],"up":false})", Who::observer,
         "forbidden"},
        {"observer pause", R"({"type":"mission","action":"resume"})", Who::observer, "forbidden"},
        {"observer reset", R"({"type":"mission","action":"reset"})", Who::observer, "forbidden"},
        {"observer take_control", R"({"type":"take_control"})", Who::observer, "forbidden"},
        {"observer release_control", R"({"type":"release_control"})", Who::observer, "forbidden"},
        {"operator command", command(R"("d_speed":0.5)"), Who::operator_, "forbidden"},
        {"operator links", R"({"type":"set_links","robots":[2],"up":false})", Who::operator_,
         "forbidden"},
        {"operator resume", R"({"type":"mission","action":"resume"})", Who::operator_, "forbidden"},
        {"operator reset", R"({"type":"mission","action":"reset"})", Who::operator_, "forbidden"},
        {"operator release_control", R"({"type":"release_control"})", Who::operator_, "forbidden"},
        // Before and around hello.
        {"command before hello", command(R"("d_angle_deg":10)"), Who::fresh, "forbidden"},
        {"ping before hello", R"({"type":"ping","t":1})", Who::fresh, "forbidden"},
        {"take_control before hello", R"({"type":"take_control"})", Who::fresh, "forbidden"},
        {"links before hello", R"({"type":"set_links","robots":[1],"up":false})", Who::fresh,
         "forbidden"},
        {"hello wrong token", R"({"type":"hello","role":"operator","token":"guess-guess-guess"})",
         Who::fresh, "forbidden"},
        {"hello operator without token", R"({"type":"hello","role":"operator"})", Who::fresh,
         "bad_value"},
        {"hello token too long",
         R"({"type":"hello","role":"operator","token":")" + big_token + R"("})", Who::fresh,
         "bad_value"},
        {"hello name too long", R"({"type":"hello","name":")" + big_name + R"("})", Who::fresh,
         "bad_value"},
        {"hello role admin", R"({"type":"hello","role":"admin"})", Who::fresh, "bad_value"},
        {"hello unknown mission", R"({"type":"hello","mission":999})", Who::fresh, "not_found"},
        {"hello mission zero", R"({"type":"hello","mission":0})", Who::fresh, "bad_value"},
        {"hello replay of a missing session", R"({"type":"hello","replay":999})", Who::fresh,
         "not_found"},
        {"hello extra field", R"({"type":"hello","admin":true})", Who::fresh, "bad_value"},
        // What closes the connection.
        {"binary frame", std::string("\x53\x57\x50\x46\x02\x01", 6), Who::observer, "", 1003, true},
        {"text over 64 KiB", std::string(70000, ' '), Who::observer, "", 1009},
        {"invalid UTF-8", "{\"type\":\"ping\",\"t\":1,\"x\":\"\xff\xfe\"}", Who::observer, "",
         1007},
    };
}

// The next reply to a message (error, ack, pong or welcome), skipping frames and broadcasts.
json next_reply(WsClient& client) {
    const auto message = client.read_until(
        [](const WsMessage& m) {
            if (m.binary)
                return false;
            const auto type = json::parse(m.data)["type"];
            return type == "error" || type == "ack" || type == "pong" || type == "welcome";
        },
        5s);
    if (!message)
        return json{{"type", "none"}};
    return json::parse(message->data);
}

// The paused mission as a new observer first sees it: tick, summary and robots, without sent_at.
std::string mission_picture(std::uint16_t port) {
    WsClient c(port);
    hello_observer(c, "picture");
    const std::string frame = c.read_frame();
    return frame.substr(8, 72) + frame.substr(88);
}

struct RecordingCounts {
    std::size_t commands = 0;
    std::multiset<std::string> events;  // kinds other than join and leave
};

RecordingCounts recording(std::uint16_t port) {
    std::this_thread::sleep_for(600ms);  // the recorder commits every 250 ms
    const auto session = json::parse(http_get(port, "/api/sessions/1").body);
    RecordingCounts counts;
    counts.commands = session["commands"].size();
    for (const auto& e : session["events"]) {
        const auto kind = e["kind"].get<std::string>();
        if (kind != "join" && kind != "leave")
            counts.events.insert(kind);
    }
    return counts;
}

}  // namespace

TEST(Hostile, EveryMessageOfTheCorpusGetsItsDocumentedAnswerAndChangesNothing) {
    ServerProcess server(server_args());
    WsClient pilot(server.port());
    become_pilot(pilot, "pilot");
    pilot.send_text(R"({"type":"mission","action":"pause"})");
    pilot.read_until([](const WsMessage& m) { return m.binary && decode(m.data).flags & 1; }, 5s);
    WsClient observer(server.port());
    hello_observer(observer, "observer");
    WsClient other(server.port());
    hello_operator(other, "other operator");

    const std::string picture = mission_picture(server.port());
    const RecordingCounts before = recording(server.port());
    const double accepted_before = metric(server.port(), "swarmpilot_commands_accepted_total");

    const auto cases = corpus();
    ASSERT_GE(cases.size(), 60u);
    int closes = 0;
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        std::unique_ptr<WsClient> fresh;
        WsClient* to = &pilot;
        if (c.who == Who::observer)
            to = &observer;
        if (c.who == Who::operator_)
            to = &other;
        if (c.who == Who::fresh || c.close) {
            fresh = std::make_unique<WsClient>(server.port());
            if (c.who != Who::fresh)
                hello_observer(*fresh, "doomed");
            to = fresh.get();
        }
        if (c.binary)
            to->send_binary(c.text);
        else
            to->send_text(c.text);
        if (c.close) {
            EXPECT_FALSE(to->read_until([](const WsMessage&) { return false; }, 5s));
            EXPECT_EQ(to->close_code(), c.close);
            ++closes;
            continue;
        }
        const json reply = next_reply(*to);
        EXPECT_EQ(reply["type"], "error") << reply.dump();
        EXPECT_EQ(reply.value("code", ""), c.error) << reply.dump();
        EXPECT_FALSE(reply.value("message", "").empty());
        // The connection goes on (a fresh one answers "forbidden" to a ping before hello).
        to->send_text(R"({"type":"ping","t":7})");
        const json pong = next_reply(*to);
        EXPECT_TRUE(pong["type"] == "pong" ||
                    (c.who == Who::fresh && pong.value("code", "") == "forbidden"))
            << pong.dump();
        std::this_thread::sleep_for(45ms);  // two messages a case: within 50 a second
    }
    std::cout << cases.size() << " hostile messages, " << closes << " of them closing\n";

    EXPECT_EQ(mission_picture(server.port()), picture) << "a hostile message changed the mission";
    const RecordingCounts after = recording(server.port());
    EXPECT_EQ(after.commands, before.commands);
    EXPECT_EQ(after.events, before.events);
    EXPECT_EQ(metric(server.port(), "swarmpilot_commands_accepted_total"), accepted_before);
    // The pilot is still the pilot and can still steer.
    pilot.send_text(R"({"type":"command","seq":99,"d_angle_deg":1})");
    EXPECT_EQ(next_reply(pilot)["type"], "ack");
}

TEST(Hostile, AFloodIsRateLimitedAndAFloodThatNeverStopsIsClosed) {
    ServerProcess server(server_args());
    WsClient pilot(server.port());
    become_pilot(pilot, "pilot");
    // A burst of valid commands: at most the burst (100) and the rate (50/s) are taken.
    const auto began = std::chrono::steady_clock::now();
    for (int i = 0; i < 300; ++i)
        pilot.send_text(R"({"type":"command","seq":)" + std::to_string(i) +
                        R"(,"d_angle_deg":0.1})");
    int acks = 0, limited = 0;
    while (acks + limited < 300) {
        const json reply = next_reply(pilot);
        ASSERT_NE(reply["type"], "none") << acks << " acks, " << limited << " limited";
        if (reply["type"] == "ack")
            ++acks;
        else if (reply.value("code", "") == "rate_limited")
            ++limited;
        else
            ADD_FAILURE() << reply.dump();
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    EXPECT_LE(acks, 100 + static_cast<int>(50 * seconds) + 1);
    EXPECT_GE(limited, 100);
    std::this_thread::sleep_for(1s);
    pilot.send_text(R"({"type":"ping","t":1})");
    EXPECT_EQ(next_reply(pilot)["type"], "pong");  // a burst costs the messages, not the link

    // A client that keeps flooding is closed with 1008 once 5 s worth of refusals are spent.
    WsClient flooder(server.port());
    hello_observer(flooder, "flooder");
    try {
        for (int i = 0; i < 1000; ++i)
            flooder.send_text(R"({"type":"ping","t":1})");
    } catch (const std::exception&) {
        // the server closed the connection while the flood went on
    }
    EXPECT_FALSE(flooder.read_until([](const WsMessage&) { return false; }, 10s));
    EXPECT_EQ(flooder.close_code(), 1008);
    EXPECT_EQ(
        metric(server.port(),
               "swarmpilot_connections_closed_total{protocol=\"native\",reason=\"flooding\"}"),
        1);
    pilot.send_text(R"({"type":"ping","t":2})");
    EXPECT_EQ(next_reply(pilot)["type"], "pong");
}

// PROTOCOL.md's Limits: a single burst closes the connection only when it holds more than both
// budgets, 100 messages taken and 250 refused (the rate refills both by 50 a second).
TEST(Hostile, ABurstWithinBothBudgetsIsAnsweredAndOneBeyondThemIsClosed) {
    ServerProcess server(server_args());
    WsClient within(server.port());
    hello_observer(within, "within");
    for (int i = 0; i < 300; ++i)
        within.send_text(R"({"type":"ping","t":1})");
    int pongs = 0, limited = 0;
    while (pongs + limited < 300) {
        const json reply = next_reply(within);
        ASSERT_NE(reply["type"], "none") << pongs << " pongs, " << limited << " limited";
        (reply["type"] == "pong" ? pongs : limited) += 1;
    }
    EXPECT_GE(pongs, 100);
    EXPECT_GE(limited, 150);
    std::this_thread::sleep_for(1s);
    within.send_text(R"({"type":"ping","t":2})");
    EXPECT_EQ(next_reply(within)["type"], "pong");  // still open

    WsClient beyond(server.port());
    hello_observer(beyond, "beyond");
    try {
        for (int i = 0; i < 450; ++i)
            beyond.send_text(R"({"type":"ping","t":1})");
    } catch (const std::exception&) {
        // closed while the burst went on
    }
    EXPECT_FALSE(beyond.read_until([](const WsMessage&) { return false; }, 10s));
    EXPECT_EQ(beyond.close_code(), 1008);
}

// --- the Foxglove protocol ------------------------------------------------------------------

namespace {

struct HostileFoxglove {
    std::string name;
    std::string data;
    bool binary = false;
    bool from_operator = false;  // else an observer (no token)
    int level = 2;               // the expected status level (1 warning, 2 error); 0: a close
    int close = 0;
};

// A client message data message: opcode 1, the client channel id, the payload.
std::string message_data(std::uint32_t channel, const std::string& payload) {
    std::string out(5, '\0');
    out[0] = 1;
    for (int i = 0; i < 4; ++i)
        out[1 + i] = static_cast<char>(channel >> (8 * i) & 0xff);
    return out + payload;
}

std::vector<HostileFoxglove> foxglove_corpus() {
    const std::string subscribe = R"({"op":"subscribe","subscriptions":)";
    std::string many = "[";
    for (int i = 0; i < 65; ++i)
        many += (i ? "," : "") + std::string(R"({"id":)") + std::to_string(100 + i) +
                R"(,"channelId":1})";
    many += "]";
    const std::string advertise =
        R"({"op":"advertise","channels":[{"id":7,"topic":"/swarm/command","encoding":"json","schemaName":"swarmpilot.ManualCommand"}]})";
    return {
        {"truncated object", "{"},
        {"array", "[1,2]"},
        {"no op", "{}"},
        {"op number", R"({"op":5})"},
        {"unknown op", R"({"op":"teleport"})"},
        {"nesting 2000",
         R"({"op":"subscribe","x":)" + std::string(2000, '[') + std::string(2000, ']') + "}"},
        {"subscribe without subscriptions", R"({"op":"subscribe"})"},
        {"subscriptions not an array", subscribe + R"("all"})"},
        {"unknown channel", subscribe + R"([{"id":1,"channelId":99}])"},
        {"negative subscription id", subscribe + R"([{"id":-1,"channelId":1}])"},
        {"fractional channel id", subscribe + R"([{"id":1,"channelId":1.5}])"},
        {"65 subscriptions", subscribe + many + "}"},
        {"unsubscribe unknown", R"({"op":"unsubscribe","subscriptionIds":[77]})"},
        {"parameters", R"({"op":"getParameters","parameterNames":["a"]})"},
        {"asset", R"({"op":"fetchAsset","uri":"file:///etc/passwd","requestId":1})"},
        {"observer advertises", advertise, false, false, 1},
        {"observer publishes", message_data(7, R"({"d_angle_deg":5})"), true, false, 1},
        {"another topic",
         R"({"op":"advertise","channels":[{"id":8,"topic":"/cmd_vel","encoding":"json","schemaName":"x"}]})",
         false, true},
        {"protobuf",
         R"({"op":"advertise","channels":[{"id":8,"topic":"/swarm/command","encoding":"protobuf","schemaName":"x"}]})",
         false, true},
        {"empty binary", "", true, true},
        {"unknown opcode", std::string("\x07\x00\x00\x00\x00", 5), true, true},
        {"service call", std::string("\x02\x01\x00\x00\x00", 5), true, true},
        {"short message data", std::string("\x01\x07\x00", 3), true, true},
        {"unadvertised channel", message_data(9, R"({"d_angle_deg":5})"), true, true},
        {"payload not JSON", message_data(7, "turn left"), true, true},
        {"payload an array", message_data(7, "[5]"), true, true},
        {"angle out of range", message_data(7, R"({"d_angle_deg":90})"), true, true},
        {"angle a string", message_data(7, R"({"d_angle_deg":"5"})"), true, true},
        {"extra field", message_data(7, R"({"d_angle_deg":5,"boost":1})"), true, true},
        {"payload over 4 KiB", message_data(7, std::string(5000, ' ') + "{}"), true, true},
        // Valid, but a native client holds the pilot seat: refused with a warning.
        {"seat taken", message_data(7, R"({"d_angle_deg":5})"), true, true, 1},
        {"over 64 KiB", std::string(70000, ' '), false, true, 0, 1009},
    };
}

// The next status message (skipping the ticks' binary messages); null JSON on timeout.
json next_status(WsClient& client) {
    const auto m = client.read_until(
        [](const WsMessage& m) { return !m.binary && json::parse(m.data)["op"] == "status"; }, 5s);
    return m ? json::parse(m->data) : json();
}

WsOptions foxglove(const std::string& query = "") {
    WsOptions o;
    o.target = "/ws" + query;
    o.subprotocols = "foxglove.websocket.v1";
    return o;
}

}  // namespace

TEST(Hostile, FoxgloveMessagesOfTheCorpusGetAStatusOrACloseAndChangeNothing) {
    ServerProcess server(server_args());
    WsClient pilot(server.port());
    become_pilot(pilot, "pilot");
    pilot.send_text(R"({"type":"mission","action":"pause"})");
    pilot.read_until([](const WsMessage& m) { return m.binary && decode(m.data).flags & 1; }, 5s);
    WsClient observer(server.port(), foxglove());
    WsClient op(server.port(), foxglove("?token=" + kTestToken));
    ASSERT_EQ(op.subprotocol(), "foxglove.websocket.v1");
    op.send_text(
        R"({"op":"advertise","channels":[{"id":7,"topic":"/swarm/command","encoding":"json","schemaName":"swarmpilot.ManualCommand"}]})");

    const std::string picture = mission_picture(server.port());
    const RecordingCounts before = recording(server.port());

    const auto cases = foxglove_corpus();
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        std::unique_ptr<WsClient> doomed;
        WsClient* to = c.from_operator ? &op : &observer;
        if (c.close) {
            doomed = std::make_unique<WsClient>(server.port(), foxglove());
            to = doomed.get();
        }
        if (c.binary)
            to->send_binary(c.data);
        else
            to->send_text(c.data);
        if (c.close) {
            EXPECT_FALSE(to->read_until([](const WsMessage&) { return false; }, 5s));
            EXPECT_EQ(to->close_code(), c.close);
            continue;
        }
        const json status = next_status(*to);
        EXPECT_EQ(status.value("level", -1), c.level) << status.dump();
        EXPECT_FALSE(status.value("message", "").empty());
        // The connection goes on: an unknown unsubscribe is answered with its own status.
        to->send_text(R"({"op":"unsubscribe","subscriptionIds":[424242]})");
        EXPECT_NE(next_status(*to).value("message", "").find("424242"), std::string::npos);
        std::this_thread::sleep_for(45ms);  // two messages a case: within 50 a second
    }
    std::cout << cases.size() << " hostile Foxglove messages\n";

    EXPECT_EQ(mission_picture(server.port()), picture) << "a hostile message changed the mission";
    const RecordingCounts after = recording(server.port());
    EXPECT_EQ(after.commands, before.commands);
    EXPECT_EQ(after.events, before.events);
    pilot.send_text(R"({"type":"command","seq":99,"d_angle_deg":1})");
    EXPECT_EQ(next_reply(pilot)["type"], "ack");
}

// A wrong token or an unknown mission is refused before the upgrade, with the reason.
TEST(Hostile, AFoxgloveUpgradeWithAWrongTokenOrMissionIsRefused) {
    ServerProcess server(server_args());
    EXPECT_THROW(WsClient(server.port(), foxglove("?token=not-the-token")), std::runtime_error);
    EXPECT_THROW(WsClient(server.port(), foxglove("?mission=99")), std::runtime_error);
    EXPECT_THROW(WsClient(server.port(), foxglove("?mission=one")), std::runtime_error);
    EXPECT_EQ(metric(server.port(), "swarmpilot_connections_refused_total{reason=\"token\"}"), 1);
    EXPECT_EQ(metric(server.port(), "swarmpilot_operator_token_refused_total{via=\"foxglove\"}"),
              1);
    WsClient fine(server.port(), foxglove("?mission=1"));
    EXPECT_EQ(fine.subprotocol(), "foxglove.websocket.v1");
    WsClient native(server.port());
    EXPECT_EQ(native.subprotocol(), "");
}
