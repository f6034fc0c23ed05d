// Recording and replay through the real interfaces: a live server writes the session, the CLI
// verifies and exports it, a restarted server replays it over the socket and the HTTP API.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <csignal>
#include <filesystem>
#include <functional>
#include <random>
#include <thread>

#include "db/database.hpp"
#include "db/statement.hpp"
#include "live_server.hpp"
#include "scratch.hpp"
#include "server_process.hpp"

using namespace std::chrono_literals;
using namespace testing_support;
using nlohmann::json;

namespace {

// Reads frames until one of `tick` (control messages may overtake a frame, and a frame that is
// still waiting when a newer one comes is replaced by it).
proto::StateFrame frame_at(WsClient& viewer, std::uint64_t tick) {
    const auto message = viewer.read_until(
        [tick](const WsMessage& m) { return m.binary && decode(m.data).tick == tick; }, 10s);
    if (!message)
        throw std::runtime_error("no frame of tick " + std::to_string(tick));
    return decode(message->data);
}

// Reads until a replay_status that `wanted` accepts (each replay action answers with one, and
// earlier ones may still be on their way).
json status_where(WsClient& viewer, const std::function<bool(const json&)>& wanted) {
    json found;
    const auto message = viewer.read_until(
        [&](const WsMessage& m) {
            if (m.binary)
                return false;
            found = json::parse(m.data);
            return found["type"] == "replay_status" && wanted(found);
        },
        10s);
    if (!message)
        throw std::runtime_error("no such replay_status");
    return found;
}

std::string fresh_db(const std::string& tag) {
    const auto path = testing_support::scratch_dir() / ("rec-" + tag + ".db");
    for (const char* suffix : {"", "-wal", "-shm"})
        std::filesystem::remove(path.string() + suffix);
    return path.string();
}

std::vector<std::string> args_for(const std::string& db, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"--db",     db,           "--operator-token",
                                     kTestToken, "--scenario", "open_field"};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
}

void send_command(WsClient& pilot, int seq, double d_angle_deg, double d_speed = 0) {
    pilot.send_text(R"({"type":"command","seq":)" + std::to_string(seq) + R"(,"d_angle_deg":)" +
                    std::to_string(d_angle_deg) + R"(,"d_speed":)" + std::to_string(d_speed) + "}");
}

// A live session with everything the replay must reproduce: commands (several in one tick, too),
// a hand-over, link failures and restorations. Returns the last tick a client saw.
std::uint64_t fly_a_session(std::uint16_t port) {
    WsClient ana(port), ben(port);
    become_pilot(ana, "ana");
    for (int seq = 0; seq < 20; ++seq) {
        send_command(ana, seq, seq % 2 ? 6 : -4, 0.01);
        if (seq % 5 == 0)
            send_command(ana, 100 + seq, 3);  // the same tick, merged
        ana.read_type("ack");
        ana.read_frame();
    }
    ana.send_text(R"({"type":"set_links","robots":[1,4,9],"up":false})");
    ana.read_type("event");
    become_pilot(ben, "ben");
    for (int seq = 0; seq < 20; ++seq) {
        send_command(ben, seq, 5, -0.01);
        ben.read_type("ack");
        ben.read_frame();
    }
    ben.send_text(R"({"type":"set_links","robots":[4],"up":true})");
    ben.read_type("event");
    ben.send_text(R"({"type":"mission","action":"pause"})");
    ben.read_type("event");
    ben.send_text(R"({"type":"mission","action":"resume"})");
    ben.read_type("event");
    std::uint64_t last = 0;
    for (int k = 0; k < 10; ++k)
        last = decode(ben.read_frame()).tick;
    return last;
}

}  // namespace

TEST(Recording, ALiveSessionVerifiesAndReplaysOverTheSocket) {
    const std::string db = fresh_db("live");
    std::uint64_t seen = 0;
    {
        ServerProcess server(args_for(db));
        seen = fly_a_session(server.port());
        EXPECT_EQ(WEXITSTATUS(server.stop(SIGTERM)), 0);
    }
    const auto verify = run_swarmpilot("sessions --db " + db + " verify 1");
    EXPECT_EQ(verify.exit_code, 0) << verify.output;
    EXPECT_NE(verify.output.find("session 1: ok"), std::string::npos) << verify.output;
    const auto show = run_swarmpilot("sessions --db " + db + " show 1");
    ASSERT_EQ(show.exit_code, 0) << show.output;
    const json session = json::parse(show.output.substr(show.output.find('{')));
    EXPECT_EQ(session["end_reason"], "shutdown");
    EXPECT_GE(session["commands"].get<int>(), 44);
    EXPECT_GE(session["last_tick"].get<std::uint64_t>(), seen);
    EXPECT_EQ(session["hashes"].get<std::uint64_t>(),
              session["last_tick"].get<std::uint64_t>() + 1);
    const auto list = run_swarmpilot("sessions --db " + db + " list");
    EXPECT_NE(list.output.find("shutdown"), std::string::npos) << list.output;
    const std::string csv = db + ".csv";
    const auto exported =
        run_swarmpilot("sessions --db " + db + " export 1 --every 30 --out " + csv);
    ASSERT_EQ(exported.exit_code, 0) << exported.output;
    const std::string text = read_file(csv);
    EXPECT_EQ(text.rfind("tick,robot,x,y,heading,speed,mu,link\n", 0), 0u);
    EXPECT_NE(text.find("\n30,29,"), std::string::npos);  // tick 30, the last of 30 robots
    std::filesystem::remove(csv);

    // A restarted server replays it: seeking lands where playing through lands.
    ServerProcess server(args_for(db));
    WsClient viewer(server.port());
    viewer.send_text(R"({"type":"hello","replay":1})");
    const json welcome = viewer.read_type("welcome");
    EXPECT_EQ(welcome["role"], "replay");
    EXPECT_EQ(welcome["mission"]["id"], 1);
    const json status = viewer.read_type("replay_status");
    const auto last_tick = status["last_tick"].get<std::uint64_t>();
    EXPECT_EQ(last_tick, session["last_tick"].get<std::uint64_t>());
    std::mt19937 random(5);
    for (int k = 0; k < 4; ++k) {
        const auto tick = std::uniform_int_distribution<std::uint64_t>(1, last_tick)(random);
        viewer.send_text(R"({"type":"replay","action":"seek","tick":)" + std::to_string(tick) +
                         "}");
        const auto sought = frame_at(viewer, tick);
        EXPECT_EQ(sought.kind, proto::FrameKind::replay);
        viewer.send_text(R"({"type":"replay","action":"seek","tick":0})");
        frame_at(viewer, 0);
        viewer.send_text(R"({"type":"replay","action":"step","ticks":)" + std::to_string(tick) +
                         "}");
        const auto stepped = frame_at(viewer, tick);
        EXPECT_EQ(proto::encode_frame(stepped).substr(88), proto::encode_frame(sought).substr(88))
            << "the robots differ at tick " << tick;
    }
    viewer.send_text(R"({"type":"replay","action":"seek","tick":0})");
    viewer.send_text(R"({"type":"replay","action":"speed","speed":16})");
    const json fast = status_where(viewer, [](const json& s) { return s["speed"] == 16; });
    EXPECT_TRUE(fast["divergence_tick"].is_null());
    EXPECT_GT(fast["hashes_checked"].get<int>(), 0);
    viewer.send_text(R"({"type":"replay","action":"play"})");
    // At 16x each frame moves 16 ticks on; playing stops by itself at the end.
    const auto t1 = decode(viewer.read_frame()).tick;
    const auto t2 = decode(viewer.read_frame()).tick;
    EXPECT_GE(t2, t1 + 8);
    const json end = status_where(viewer, [](const json& s) { return s["playing"] == false; });
    EXPECT_EQ(end["tick"], last_tick);
    viewer.send_text(R"({"type":"command","seq":1})");
    EXPECT_EQ(viewer.read_type("error")["code"], "forbidden");

    // A focused robot's telemetry follows the replayed frames, at the frame's tick.
    viewer.send_text(R"({"type":"focus","robot":30})");  // the session has robots 0..29
    EXPECT_EQ(viewer.read_type("error")["code"], "bad_value");
    viewer.send_text(R"({"type":"focus","robot":29})");
    viewer.send_text(R"({"type":"replay","action":"seek","tick":40})");
    const json at_40 = [&] {
        for (;;) {
            const json r = viewer.read_type("robot");
            if (r["tick"] == 40)
                return r;
        }
    }();
    EXPECT_EQ(at_40["robot"], 29);
    EXPECT_GT(at_40["d_n"].get<double>(), 0.0);
}

TEST(Recording, TheHttpApiListsShowsPlotsAndExportsSessions) {
    const std::string db = fresh_db("http");
    ServerProcess server(args_for(db));
    fly_a_session(server.port());
    const auto list = json::parse(http_get(server.port(), "/api/sessions").body);
    ASSERT_EQ(list["total"], 1);
    EXPECT_EQ(list["sessions"][0]["id"], 1);
    EXPECT_TRUE(list["sessions"][0]["end_reason"].is_null());  // still recording
    const auto detail = json::parse(http_get(server.port(), "/api/sessions/1").body);
    std::set<std::string> kinds;
    for (const auto& e : detail["events"])
        kinds.insert(e["kind"].get<std::string>());
    for (const char* kind : {"join", "take_control", "links", "pause", "resume"})
        EXPECT_TRUE(kinds.count(kind)) << kind;
    EXPECT_GE(detail["commands"].size(), 44u);
    const auto series = json::parse(http_get(server.port(), "/api/sessions/1/series").body);
    ASSERT_GT(series["tick"].size(), 10u);
    EXPECT_EQ(series["mean_mu"].size(), series["tick"].size());
    EXPECT_EQ(series["largest_group_fraction"].size(), series["tick"].size());
    EXPECT_GT(series["polarization"][5].get<double>(), 0.0);
    const auto csv = http_get(server.port(), "/api/sessions/1/export.csv?every=60");
    EXPECT_EQ(csv.status, 200);
    EXPECT_NE(csv.headers.find("text/csv"), std::string::npos);
    EXPECT_EQ(csv.body.rfind("tick,robot,", 0), 0u);
    EXPECT_EQ(http_get(server.port(), "/api/sessions/999").status, 404);
    EXPECT_EQ(http_get(server.port(), "/api/sessions/999/series").status, 404);
    const auto mcap = http_get(server.port(), "/api/sessions/1/export.mcap?every=30");
    EXPECT_EQ(mcap.status, 200);
    EXPECT_NE(mcap.headers.find("session-1.mcap"), std::string::npos);
    EXPECT_EQ(mcap.body.substr(0, 8), std::string("\x89MCAP0\r\n", 8));  // and at the end
    EXPECT_EQ(mcap.body.substr(mcap.body.size() - 8), std::string("\x89MCAP0\r\n", 8));
    EXPECT_EQ(http_get(server.port(), "/api/sessions/999/export.mcap").status, 404);
    // Query numbers out of their documented ranges are refused by name, never clamped.
    for (const auto& [target, words] : std::vector<std::pair<std::string, std::string>>{
             {"/api/sessions/1/export.csv?every=0",
              "every: must be a whole number in [1, 1000000], got '0'"},
             {"/api/sessions/1/export.mcap?every=-2",
              "every: must be a whole number in [1, 1000000]"},
             {"/api/sessions?limit=-3", "limit: must be a whole number in [1, 500], got '-3'"},
             {"/api/sessions?limit=501", "limit: must be a whole number in [1, 500]"},
             {"/api/sessions?offset=-1", "offset: must be a whole number in [0, "},
             {"/api/sessions?limit=ten", "got 'ten'"}}) {
        const auto refused = http_get(server.port(), target);
        EXPECT_EQ(refused.status, 400) << target;
        EXPECT_NE(refused.body.find(words), std::string::npos) << target << ": " << refused.body;
    }
    EXPECT_EQ(json::parse(http_get(server.port(), "/api/sessions?limit=500").body)["limit"], 500);
    EXPECT_EQ(http_get(server.port(), "/api/sessions/abc").status, 404);
    WsClient viewer(server.port());
    viewer.send_text(R"({"type":"hello","replay":999})");
    EXPECT_EQ(viewer.read_type("error")["code"], "not_found");
    viewer.send_text(R"({"type":"hello","replay":1})");  // the connection may try again
    EXPECT_EQ(viewer.read_type("welcome")["role"], "replay");
}

TEST(Recording, AKilledServerLeavesASoundDatabaseThatReplaysToNearTheKill) {
    const std::string db = fresh_db("kill");
    std::uint64_t seen = 0;
    {
        ServerProcess server(args_for(db));
        WsClient pilot(server.port());
        become_pilot(pilot, "pilot");
        for (int seq = 0; seq < 60; ++seq) {
            send_command(pilot, seq, 4);
            pilot.read_type("ack");
            seen = decode(pilot.read_frame()).tick;
        }
        server.stop(SIGKILL);
    }
    {
        db::Database database(db);
        db::Statement check(database, "PRAGMA integrity_check");
        ASSERT_TRUE(check.step());
        EXPECT_EQ(check.text(0), "ok");
        db::Statement last(database,
                           "SELECT last_tick, ended_at IS NULL FROM sessions WHERE id = 1");
        ASSERT_TRUE(last.step());
        // Within one second (30 ticks) of the last frame a client saw before the kill.
        EXPECT_GE(last.int64(0) + 30, static_cast<std::int64_t>(seen));
        EXPECT_EQ(last.int64(1), 1) << "the session was still open at the kill";
    }
    ServerProcess restarted(args_for(db));
    EXPECT_NE(restarted.output().find("1 session(s) left open by an earlier crash marked crashed"),
              std::string::npos)
        << restarted.output();
    // The crashed one and the restarted server's own (written within a batch, 250 ms).
    json list;
    for (int attempt = 0; attempt < 50 && !(list.is_object() && list["total"] == 2); ++attempt) {
        std::this_thread::sleep_for(100ms);
        list = json::parse(http_get(restarted.port(), "/api/sessions").body);
    }
    EXPECT_EQ(list["total"], 2);
    EXPECT_EQ(list["sessions"][1]["end_reason"], "crashed");
    const auto verify = run_swarmpilot("sessions --db " + db + " verify 1");
    EXPECT_EQ(verify.exit_code, 0) << verify.output;
}

TEST(Recording, VerifyFailsOnATamperedSessionAndUnknownIdsAreErrors) {
    const std::string db = fresh_db("tamper");
    {
        ServerProcess server(args_for(db));
        fly_a_session(server.port());
        server.stop(SIGTERM);
    }
    {
        db::Database database(db);
        database.execute("UPDATE commands SET d_angle_deg = d_angle_deg + 1 WHERE rowid = 3");
    }
    const auto verify = run_swarmpilot("sessions --db " + db + " verify 1");
    EXPECT_EQ(verify.exit_code, 1) << verify.output;
    EXPECT_NE(verify.output.find("MISMATCH at tick"), std::string::npos) << verify.output;
    EXPECT_EQ(run_swarmpilot("sessions --db " + db + " verify 42").exit_code, 2);
    EXPECT_EQ(run_swarmpilot("sessions --db /nonexistent/x.db list").exit_code, 2);
}
