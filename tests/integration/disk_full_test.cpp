// A store that runs out of room mid-session: the server runs under a file size limit (RLIMIT_FSIZE,
// what `ulimit -f` sets, so any user can run this), which used to kill it with SIGXFSZ once the
// log reached the limit. Now the write fails, the recorder stops that session cleanly and the live
// mission goes on; once the limit is lifted the next session records again, without a restart.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <csignal>
#include <cstring>
#include <filesystem>
#include <functional>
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

std::uintmax_t size_or_zero(const std::string& path) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    return ec ? 0 : size;
}

void limit_file_size(pid_t pid, rlim_t bytes) {
    const rlimit limit{bytes, RLIM_INFINITY};
    ASSERT_EQ(prlimit(pid, RLIMIT_FSIZE, &limit, nullptr), 0) << std::strerror(errno);
}

// Reads frames (so the server never sees a stalled client) until `done` or `timeout`; returns the
// last tick seen.
std::uint64_t watch_until(WsClient& viewer, std::chrono::seconds timeout,
                          const std::function<bool()>& done) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::uint64_t tick = 0;
    while (std::chrono::steady_clock::now() < deadline) {
        tick = decode(viewer.read_frame()).tick;
        if (done())
            break;
    }
    return tick;
}

json session(std::uint16_t port, int id) {
    return json::parse(http_get(port, "/api/sessions/" + std::to_string(id)).body);
}

}  // namespace

TEST(DiskFull, TheMissionOutlivesAFullStoreAndTheNextSessionRecordsOnceThereIsRoom) {
    const auto db = (scratch_dir() / "disk-full.db").string();
    for (const char* suffix : {"", "-wal", "-shm"})
        std::filesystem::remove(db + suffix);
    ServerProcess server({"--db", db, "--operator-token", kTestToken, "--scenario",
                          temp_scenario("disk-full", 1000)});
    WsClient watcher(server.port());
    hello_observer(watcher);
    // Two seconds recorded (committed every 250 ms), then 256 KiB more room than the files use.
    const std::uint64_t seen_before = watch_until(watcher, 2s, [] { return false; });
    watch_until(watcher, 1s, [] { return false; });
    limit_file_size(server.pid(),
                    std::max(size_or_zero(db), size_or_zero(db + "-wal")) + (256 << 10));

    watch_until(watcher, 60s, [&] {
        return metric(server.port(), "swarmpilot_recorder_write_errors_total") > 0;
    });
    ASSERT_GE(metric(server.port(), "swarmpilot_recorder_write_errors_total"), 1)
        << "the store never filled up";
    EXPECT_EQ(metric(server.port(), "swarmpilot_recorder_sessions_stopped_total"), 1);
    EXPECT_EQ(metric(server.port(), "swarmpilot_recorder_writing"), 0);
    // The mission and its clients go on: frames keep coming, ten seconds' worth.
    const std::uint64_t at_failure = decode(watcher.read_frame()).tick;
    const std::uint64_t later = watch_until(watcher, 10s, [] { return false; });
    EXPECT_GE(later, at_failure + 100) << "the mission stopped ticking";
    EXPECT_EQ(http_get(server.port(), "/healthz").status, 200);
    // The session says it is incomplete, with the last tick that made it to the store.
    json first;
    watch_until(watcher, 10s, [&] {
        first = session(server.port(), 1);
        return first.value("end_reason", json()) == "incomplete";
    });
    EXPECT_EQ(first["end_reason"], "incomplete") << first.dump();
    const auto last_stored = first["last_tick"].get<std::uint64_t>();
    EXPECT_GE(last_stored, seen_before) << "ticks committed before the limit were lost";
    EXPECT_LT(last_stored, later);

    // Room again: a reset begins session 2, which records.
    limit_file_size(server.pid(), RLIM_INFINITY);
    WsClient pilot(server.port());
    become_pilot(pilot, "pilot");
    pilot.send_text(R"({"type":"mission","action":"reset"})");
    pilot.read_type("event");
    json second;
    watch_until(watcher, 20s, [&] {
        second = session(server.port(), 2);
        return second.value("last_tick", 0) >= 60;
    });
    EXPECT_GE(second.value("last_tick", 0), 60) << second.dump();
    EXPECT_EQ(metric(server.port(), "swarmpilot_recorder_writing"), 1);
    const int status = server.stop(SIGTERM);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status << server.output();
    EXPECT_NE(server.output().find("recording of session 1 stopped (incomplete, last stored tick"),
              std::string::npos)
        << server.output();

    {
        db::Database database(db);
        db::Statement check(database, "PRAGMA integrity_check");
        ASSERT_TRUE(check.step());
        EXPECT_EQ(check.text(0), "ok");
    }
    for (const int id : {1, 2}) {
        const auto verify = run_swarmpilot("sessions --db " + db + " verify " + std::to_string(id));
        EXPECT_EQ(verify.exit_code, 0) << verify.output;
        EXPECT_NE(verify.output.find("session " + std::to_string(id) + ": ok"), std::string::npos)
            << verify.output;
    }
    const auto verify_first = run_swarmpilot("sessions --db " + db + " verify 1");
    EXPECT_NE(verify_first.output.find("ticks 0 to " + std::to_string(last_stored)),
              std::string::npos)
        << verify_first.output;
}
