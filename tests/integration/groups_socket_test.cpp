// Commands addressed to a group over the socket: the pilot's command to group a is acked and
// recorded with its group, one naming a group the mission lacks (or no valid name) gets a
// bad_value error and changes nothing, and the recorded session replays with every hash matching.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "db/session_store.hpp"
#include "live_server.hpp"
#include "scratch.hpp"
#include "server_process.hpp"

using namespace testing_support;
using nlohmann::json;

TEST(GroupsSocket, APilotsCommandToOneGroupIsTakenRecordedAndReplayed) {
    const std::string dir = fresh_temp_dir("groups-socket");
    std::ofstream(dir + "/two.json") << R"({
      "name": "two_groups", "world": {"bounds": [0, 0, 60, 60]},
      "swarm": {"count": 12, "groups": [
        {"name": "a", "count": 6, "spawn": {"box": [20, 20, 28, 28]}, "heading_deg": 0},
        {"name": "b", "count": 6, "spawn": {"box": [32, 32, 40, 40]}, "heading_deg": 90}]},
      "sim": {"seed": 3}})";
    const std::string db = dir + "/groups.db";
    {
        ServerProcess server(
            {"--db", db, "--operator-token", kTestToken, "--scenario", dir + "/two.json"});
        WsClient pilot(server.port());
        become_pilot(pilot, "ana");
        int seq = 0;
        for (const char* group : {"a", "b", "a"}) {
            pilot.send_text(
                json({{"type", "command"}, {"seq", ++seq}, {"d_angle_deg", 15}, {"group", group}})
                    .dump());
            EXPECT_EQ(pilot.read_type("ack")["seq"], seq);
            pilot.read_frame();
        }
        pilot.send_text(R"({"type":"command","seq":10,"d_angle_deg":5,"group":"c"})");
        const json unknown = pilot.read_type("error");
        EXPECT_EQ(unknown["code"], "bad_value");
        EXPECT_EQ(unknown["message"], "command.group: names no group of this mission (a, b)");
        pilot.send_text(R"({"type":"command","seq":11,"d_angle_deg":5,"group":"Room A"})");
        EXPECT_EQ(pilot.read_type("error")["ref_seq"], 11);
        pilot.send_text(R"({"type":"command","seq":12,"d_speed":0.1})");
        EXPECT_EQ(pilot.read_type("ack")["seq"], 12) << "the connection goes on";
        pilot.read_frame();
        pilot.read_frame();
        EXPECT_EQ(server.stop(SIGTERM), 0) << "stopped cleanly, its recording committed";
    }
    db::SessionStore store(db, db::Database::Access::read_only);
    const auto sessions = store.list(0, 10);
    ASSERT_EQ(sessions.size(), 1u);
    const auto log = store.load(sessions[0].id);
    ASSERT_TRUE(log) << "session " << sessions[0].id;
    ASSERT_EQ(log->commands.size(), 4u) << "the refused ones are not recorded";
    EXPECT_EQ(log->commands[0].group, "a");
    EXPECT_EQ(log->commands[1].group, "b");
    EXPECT_FALSE(log->commands[3].group) << "to every group";
    const auto verified =
        run_swarmpilot("sessions --db " + db + " verify " + std::to_string(sessions[0].id));
    EXPECT_EQ(verified.exit_code, 0) << verified.output;
}
