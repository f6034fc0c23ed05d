// Crashes: the server killed with SIGKILL at 20 random moments of a piloted mission (commands,
// link cuts, pauses, resets) over 4 databases, each restarted on the database the last kill left.
// Every database must pass PRAGMA integrity_check and every session must verify, hash for hash,
// up to its last stored tick.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <random>
#include <thread>

#include "db/database.hpp"
#include "db/statement.hpp"
#include "live_server.hpp"
#include "scratch.hpp"
#include "server_process.hpp"

using namespace std::chrono_literals;
using nlohmann::json;
using namespace testing_support;

namespace {

constexpr int kTrials = 20;
constexpr int kDatabases = 4;
// The recorder commits every 250 ms and a crash may lose the last batch (db/recorder.hpp), so a
// server killed sooner may leave no trace of its session; one that lived this long must.
constexpr auto kSurelyCommitted = 1000ms;

std::string trial_db(int k) {
    return (testing_support::scratch_dir() / ("crash-" + std::to_string(k) + ".db")).string();
}

// Steers until `deadline`: commands, now and then a link cut, a pause and
// resume, or a reset. Errors from the server (a reset in flight, say) are fine; a lost
// connection ends it.
void fly(std::uint16_t port, std::mt19937& random, std::chrono::steady_clock::time_point deadline) {
    WsClient pilot(port);
    become_pilot(pilot, "pilot");
    int seq = 0;
    while (std::chrono::steady_clock::now() < deadline) {
        const int what = std::uniform_int_distribution<int>(0, 99)(random);
        if (what < 85) {
            const double angle = std::uniform_real_distribution<double>(-8, 8)(random);
            pilot.send_text(R"({"type":"command","seq":)" + std::to_string(seq++) +
                            R"(,"d_angle_deg":)" + std::to_string(angle) + R"(,"d_zones":0.01})");
        } else if (what < 93) {
            const int robot = std::uniform_int_distribution<int>(0, 29)(random);
            pilot.send_text(R"({"type":"set_links","robots":[)" + std::to_string(robot) +
                            R"(],"up":)" + (what % 2 ? "true" : "false") + "}");
        } else if (what < 97) {
            pilot.send_text(R"({"type":"mission","action":"pause"})");
            pilot.send_text(R"({"type":"mission","action":"resume"})");
        } else {
            pilot.send_text(R"({"type":"mission","action":"reset"})");
        }
        // 25 actions a second, within the 50 messages a second a client may send; read what
        // came meanwhile.
        const auto next = std::chrono::steady_clock::now() + 40ms;
        while (std::chrono::steady_clock::now() < next) {
            if (!pilot.read(5ms) && !pilot.is_open())
                return;
        }
    }
}

}  // namespace

TEST(Crash, TwentyKillsLeaveSoundDatabasesWhoseSessionsAllVerify) {
    for (int d = 0; d < kDatabases; ++d) {
        for (const char* suffix : {"", "-wal", "-shm"})
            std::filesystem::remove(trial_db(d) + suffix);
    }
    std::mt19937 random(20261215);
    std::vector<int> lived(kDatabases);  // starts that ran at least kSurelyCommitted
    for (int trial = 0; trial < kTrials; ++trial) {
        const std::string db = trial_db(trial % kDatabases);
        ServerProcess server(
            {"--db", db, "--operator-token", kTestToken, "--scenario", "open_field"});
        const auto delay =
            std::chrono::milliseconds(std::uniform_int_distribution<int>(0, 2500)(random));
        std::cout << "trial " << trial << ": SIGKILL after " << delay.count() << " ms\n";
        fly(server.port(), random, std::chrono::steady_clock::now() + delay);
        server.stop(SIGKILL);
        lived[trial % kDatabases] += delay >= kSurelyCommitted;
    }
    int sessions = 0;
    for (int d = 0; d < kDatabases; ++d) {
        SCOPED_TRACE(trial_db(d));
        std::int64_t count = 0;
        {
            db::Database database(trial_db(d));
            db::Statement check(database, "PRAGMA integrity_check");
            ASSERT_TRUE(check.step());
            EXPECT_EQ(check.text(0), "ok");
            db::Statement ids(database, "SELECT count(*) FROM sessions");
            ASSERT_TRUE(ids.step());
            count = ids.int64(0);
        }
        EXPECT_GE(count, lived[d]);  // a session per start that lived, one more per reset
        for (std::int64_t id = 1; id <= count; ++id) {
            const auto verify =
                run_swarmpilot("sessions --db " + trial_db(d) + " verify " + std::to_string(id));
            EXPECT_EQ(verify.exit_code, 0) << "session " << id << ": " << verify.output;
            ++sessions;
        }
    }
    std::cout << kTrials << " kills, " << kDatabases << " databases, " << sessions
              << " sessions verified\n";
}
