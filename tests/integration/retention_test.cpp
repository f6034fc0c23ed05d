// Retention and backup through the real interfaces: `serve --keep-sessions` / `--max-db-size`
// delete the oldest finished sessions as new ones end, `sessions prune` does it by hand and
// `sessions backup` copies the store, both while the server records.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <csignal>
#include <filesystem>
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

std::string fresh_db(const std::string& tag) {
    const auto path = scratch_dir() / ("retention-" + tag + ".db");
    for (const char* suffix : {"", "-wal", "-shm"})
        std::filesystem::remove(path.string() + suffix);
    return path.string();
}

// Resets the mission `times` times: each reset ends the session and begins the next.
void reset_times(WsClient& pilot, int times) {
    for (int k = 0; k < times; ++k) {
        for (int f = 0; f < 10; ++f)
            pilot.read_frame();  // a few ticks in each session
        pilot.send_text(R"({"type":"mission","action":"reset"})");
        pilot.read_type("event");
    }
}

// The session ids the server lists, newest first, once they are `wanted` (the recorder writes
// within a batch; 5 s at most), else the last list seen.
std::vector<std::int64_t> session_ids(std::uint16_t port, const std::vector<std::int64_t>& wanted) {
    std::vector<std::int64_t> ids;
    for (int attempt = 0; attempt < 50; ++attempt) {
        ids.clear();
        const json list = json::parse(http_get(port, "/api/sessions").body);
        for (const auto& s : list["sessions"])
            ids.push_back(s["id"].get<std::int64_t>());
        if (ids == wanted)
            break;
        std::this_thread::sleep_for(100ms);
    }
    return ids;
}

std::vector<std::string> args(const std::string& db, std::vector<std::string> extra) {
    std::vector<std::string> all = {"--db",     db,           "--operator-token",
                                    kTestToken, "--scenario", "open_field"};
    all.insert(all.end(), extra.begin(), extra.end());
    return all;
}

}  // namespace

TEST(Retention, KeepSessionsPruneAndBackupWhileTheServerRecords) {
    const std::string db = fresh_db("keep");
    ServerProcess server(args(db, {"--keep-sessions", "3"}));
    WsClient pilot(server.port());
    become_pilot(pilot, "pilot");
    reset_times(pilot, 5);  // sessions 1 to 6 have existed; 6 is live
    const std::vector<std::int64_t> newest_three = {6, 5, 4};
    EXPECT_EQ(session_ids(server.port(), newest_three), newest_three);
    EXPECT_EQ(metric(server.port(), "swarmpilot_recorder_sessions_pruned_total"), 3);

    const auto copy = (scratch_dir() / "retention-backup.db").string();
    std::filesystem::remove(copy);
    const auto backup = run_swarmpilot("sessions --db " + db + " backup " + copy);
    ASSERT_EQ(backup.exit_code, 0) << backup.output;
    EXPECT_NE(backup.output.find("backed up"), std::string::npos) << backup.output;
    const auto again = run_swarmpilot("sessions --db " + db + " backup " + copy);
    EXPECT_EQ(again.exit_code, 1) << "a backup must not overwrite a file";
    EXPECT_NE(again.output.find("exists already"), std::string::npos) << again.output;
    {
        db::Database database(copy);
        db::Statement check(database, "PRAGMA integrity_check");
        ASSERT_TRUE(check.step());
        EXPECT_EQ(check.text(0), "ok");
    }
    const auto listed = run_swarmpilot("sessions --db " + copy + " list");
    EXPECT_NE(listed.output.find("3 session(s) in all"), std::string::npos) << listed.output;
    const auto verified = run_swarmpilot("sessions --db " + copy + " verify 5");
    EXPECT_EQ(verified.exit_code, 0) << verified.output;

    // By hand, while the server runs: every finished session goes, the live one stays.
    const auto pruned = run_swarmpilot("sessions --db " + db + " prune --keep 0");
    ASSERT_EQ(pruned.exit_code, 0) << pruned.output;
    EXPECT_NE(pruned.output.find("deleted 2 finished session(s), ids 4 to 5; 1 left"),
              std::string::npos)
        << pruned.output;
    const std::vector<std::int64_t> live_only = {6};
    EXPECT_EQ(session_ids(server.port(), live_only), live_only);
    // The live session records on.
    for (int f = 0; f < 30; ++f)
        pilot.read_frame();
    EXPECT_EQ(WEXITSTATUS(server.stop(SIGTERM)), 0);
    const auto live = run_swarmpilot("sessions --db " + db + " verify 6");
    EXPECT_EQ(live.exit_code, 0) << live.output;
    const auto no_keep = run_swarmpilot("sessions --db " + db + " prune");
    EXPECT_NE(no_keep.exit_code, 0);
    EXPECT_NE(no_keep.output.find("--keep is required"), std::string::npos) << no_keep.output;
}

TEST(Retention, MaxDbSizeDeletesFinishedSessionsButNeverTheLiveOne) {
    const std::string db = fresh_db("size");
    ServerProcess server(args(db, {"--max-db-size", "1KiB"}));
    WsClient pilot(server.port());
    become_pilot(pilot, "pilot");
    reset_times(pilot, 3);
    // Each session is larger than a KiB, so every finished one goes as it ends.
    const std::vector<std::int64_t> live_only = {4};
    EXPECT_EQ(session_ids(server.port(), live_only), live_only);
    EXPECT_EQ(metric(server.port(), "swarmpilot_recorder_sessions_pruned_total"), 3);
    EXPECT_EQ(WEXITSTATUS(server.stop(SIGTERM)), 0);
    EXPECT_NE(server.output().find("retention deleted"), std::string::npos) << server.output();
}
