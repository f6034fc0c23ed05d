// The session store as users meet it from outside: a store they may read but not write, a file
// that is no store, two servers pointed at one store, and what "keep N" means to `serve` and to
// `sessions prune`. Each through the CLI, as the user would type it.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include "live_server.hpp"
#include "scratch.hpp"
#include "server_process.hpp"

using namespace std::chrono_literals;
using namespace testing_support;
using nlohmann::json;

namespace {

std::vector<std::string> args_for(const std::string& db, std::vector<std::string> extra = {}) {
    std::vector<std::string> all = {"--db",     db,           "--operator-token",
                                    kTestToken, "--scenario", "open_field"};
    all.insert(all.end(), extra.begin(), extra.end());
    return all;
}

std::string joined(const std::vector<std::string>& words) {
    std::string line;
    for (const auto& w : words)
        line += " " + w;
    return line;
}

// A store with `finished` + 1 sessions: `finished` ended by resets, then one ended by a clean
// shutdown, so that nothing is left open.
std::string recorded_store(const std::string& tag, int finished) {
    const auto dir = fresh_temp_dir(tag);
    const std::string db = dir + "/sessions.db";
    ServerProcess server(args_for(db));
    WsClient pilot(server.port());
    become_pilot(pilot, "pilot");
    for (int k = 0; k <= finished; ++k) {
        for (int f = 0; f < 10; ++f)
            pilot.read_frame();
        if (k < finished) {
            pilot.send_text(R"({"type":"mission","action":"reset"})");
            pilot.read_type("event");
        }
    }
    EXPECT_EQ(WEXITSTATUS(server.stop(SIGTERM)), 0);
    return db;
}

// `swarmpilot ARGS` as the user nobody (uid 65534), who may read what others may.
CommandResult as_nobody(const std::string& args) {
    return run_swarmpilot_as("setpriv --reuid=65534 --regid=65534 --clear-groups", args);
}

}  // namespace

TEST(StoreAccess, AUserWhoCannotWriteTheStoreListsShowsExportsAndVerifiesIt) {
    ASSERT_EQ(::geteuid(), 0u) << "this test drops to the user nobody, which needs root";
    const std::string db = recorded_store("readonly", 1);
    const auto folder = std::filesystem::path(db).parent_path();
    ASSERT_FALSE(std::filesystem::exists(db + "-wal")) << "a clean shutdown folds the log in";
    const auto out = folder.parent_path() / ("readonly-out-" + std::to_string(::getpid()));
    std::filesystem::create_directories(out);
    // The user may enter and read everything, and write nothing but the export's folder.
    ::chmod(scratch_dir().c_str(), 0711);
    ::chmod(folder.c_str(), 0555);
    ::chmod(db.c_str(), 0444);
    ::chmod(out.c_str(), 0777);
    const std::string before = read_file(db);

    const auto listed = as_nobody("sessions --db " + db + " list");
    EXPECT_EQ(listed.exit_code, 0) << listed.output;
    EXPECT_NE(listed.output.find("2 session(s) in all"), std::string::npos) << listed.output;
    const auto shown = as_nobody("sessions show 1 --db " + db);
    EXPECT_EQ(shown.exit_code, 0) << shown.output;
    EXPECT_NE(shown.output.find("\"end_reason\": \"reset\""), std::string::npos) << shown.output;
    const auto verified = as_nobody("sessions --db " + db + " verify 2");
    EXPECT_EQ(verified.exit_code, 0) << verified.output;
    EXPECT_NE(verified.output.find("session 2: ok"), std::string::npos) << verified.output;
    const std::string csv = (out / "one.csv").string();
    const auto exported = as_nobody("sessions --db " + db + " export 1 --out " + csv);
    EXPECT_EQ(exported.exit_code, 0) << exported.output;
    EXPECT_EQ(read_file(csv).rfind("tick,robot,", 0), 0u);
    // Writing is refused, by the file's name and SQLite's reason, and changes nothing.
    const auto pruned = as_nobody("sessions --db " + db + " prune --keep 0");
    EXPECT_NE(pruned.exit_code, 0) << pruned.output;
    EXPECT_NE(pruned.output.find(db), std::string::npos) << pruned.output;
    EXPECT_NE(pruned.output.find("readonly"), std::string::npos) << pruned.output;
    EXPECT_EQ(read_file(db), before);
    EXPECT_EQ(std::filesystem::directory_iterator(folder)->path(), db) << "nothing made beside it";

    ::chmod(folder.c_str(), 0755);
    ::chmod(db.c_str(), 0644);
    ::chmod(scratch_dir().c_str(), 0700);
    std::filesystem::remove_all(out);
}

TEST(StoreAccess, AFileThatIsNotAStoreIsNamedAndLeftAlone) {
    const auto dir = fresh_temp_dir("notadb");
    const std::string notes = dir + "/notes.txt";
    std::ofstream(notes) << "shopping: batteries, tape, 12 more robots\n";
    const std::string before = read_file(notes);
    for (const std::string& command :
         {"sessions --db " + notes + " list", "sessions --db " + notes + " verify 1",
          "sessions --db " + notes + " prune --keep 3"}) {
        const auto r = run_swarmpilot(command);
        EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.output;
        EXPECT_NE(r.output.find("'" + notes + "' is not a SQLite database"), std::string::npos)
            << command << "\n"
            << r.output;
    }
    const auto served = run_swarmpilot_as("timeout 30", "serve --port 0" + joined(args_for(notes)));
    EXPECT_NE(served.exit_code, 0);
    EXPECT_NE(served.output.find("'" + notes + "' is not a SQLite database"), std::string::npos)
        << served.output;
    EXPECT_EQ(read_file(notes), before);
}

TEST(StoreAccess, ASecondServerOnTheStoreIsRefusedWithTheHolderAndTheFirstRecordsOn) {
    const std::string db = fresh_temp_dir("two-servers") + "/sessions.db";
    ServerProcess first(args_for(db));
    WsClient watcher(first.port());
    hello_observer(watcher);
    watcher.read_frame();

    const auto second = run_swarmpilot_as("timeout 30", "serve --port 0" + joined(args_for(db)));
    EXPECT_EQ(second.exit_code, 1) << second.output;
    EXPECT_NE(second.output.find("'" + db + "' is being recorded by another swarmpilot (process " +
                                 std::to_string(first.pid()) + " on host "),
              std::string::npos)
        << second.output;
    EXPECT_EQ(read_file(db + ".lock").rfind("process " + std::to_string(first.pid()), 0), 0u);

    // The first one's session was never marked crashed, and ends as a clean shutdown.
    json live;
    for (int attempt = 0; attempt < 50 && !live.contains("end_reason"); ++attempt) {
        std::this_thread::sleep_for(100ms);  // the recorder commits within a batch
        live = json::parse(http_get(first.port(), "/api/sessions/1").body);
    }
    EXPECT_TRUE(live.contains("end_reason") && live["end_reason"].is_null()) << live.dump();
    for (int f = 0; f < 10; ++f)
        watcher.read_frame();
    EXPECT_EQ(WEXITSTATUS(first.stop(SIGTERM)), 0);
    EXPECT_FALSE(std::filesystem::exists(db + ".lock")) << "a clean stop removes the lock file";
    const auto shown = run_swarmpilot("sessions --db " + db + " show 1");
    EXPECT_NE(shown.output.find("\"end_reason\": \"shutdown\""), std::string::npos) << shown.output;

    // A killed server holds nothing: the next one takes the store and marks what it left open.
    {
        ServerProcess killed(args_for(db));
        for (int attempt = 0; attempt < 50; ++attempt) {  // until its session 2 is stored
            if (http_get(killed.port(), "/api/sessions/2").status == 200)
                break;
            std::this_thread::sleep_for(100ms);
        }
        killed.stop(SIGKILL);
    }
    ServerProcess after(args_for(db));
    EXPECT_NE(after.output().find("1 session(s) left open by an earlier crash marked crashed"),
              std::string::npos)
        << after.output();
}

TEST(StoreAccess, KeepNMeansTheSameToServeAndToPrune) {
    // Three finished sessions each: keep 0 leaves none of them, keep 2 the newest two (of all
    // sessions, a live one counting), keep all every one.
    const std::string by_hand = recorded_store("keep-prune", 2);
    const auto none = run_swarmpilot("sessions --db " + by_hand + " prune --keep all");
    EXPECT_NE(none.output.find("nothing to delete: --keep all keeps the 3 session(s)"),
              std::string::npos)
        << none.output;
    const auto pruned = run_swarmpilot("sessions --db " + by_hand + " prune --keep 0");
    EXPECT_NE(pruned.output.find("deleted 3 finished session(s), ids 1 to 3; 0 left"),
              std::string::npos)
        << pruned.output;

    const std::string served = recorded_store("keep-serve", 2);
    {
        ServerProcess server(args_for(served, {"--keep-sessions", "0"}));
        EXPECT_NE(server.output().find("retention: the newest 0 session(s) kept"),
                  std::string::npos)
            << server.output();
        json list = json::object();
        for (int attempt = 0; attempt < 50 && list.value("total", 0) != 1; ++attempt) {
            std::this_thread::sleep_for(100ms);  // the writer prunes once it has started
            list = json::parse(http_get(server.port(), "/api/sessions").body);
        }
        ASSERT_EQ(list["total"], 1) << list.dump();  // the live one, session 4
        EXPECT_EQ(list["sessions"][0]["id"], 4);
    }
    for (const std::string& bad : std::vector<std::string>{"-1", "some", "1.5"}) {
        const auto r = run_swarmpilot("serve --keep-sessions " + bad);
        EXPECT_NE(r.output.find("--keep-sessions: must be 'all' or a whole number in [0, " +
                                std::to_string(std::uint64_t{1} << 40) + "], got " + bad),
                  std::string::npos)
            << r.output;
        const auto p = run_swarmpilot("sessions --db " + served + " prune --keep " + bad);
        EXPECT_NE(p.output.find("--keep: must be 'all' or a whole number"), std::string::npos)
            << p.output;
    }
}
