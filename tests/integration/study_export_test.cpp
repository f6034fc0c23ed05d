// A study's data through the real interfaces: trials flown on a live server and recorded, their
// measures recomputed from the store by `swarmpilot sessions measures` and `study export`, equal
// to `swarmpilot run` of the same scenario, seed and commands, and the export read back by an
// independent reader (python3-pandas).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "db/schema.hpp"
#include "db/session_store.hpp"
#include "db/study_store.hpp"
#include "live_server.hpp"
#include "scratch.hpp"
#include "server_process.hpp"
#include "study/questionnaires.hpp"
#include "study/study_records.hpp"

using namespace std::chrono_literals;
using namespace testing_support;
using nlohmann::json;

namespace {

const std::string kSource = SWARM_SOURCE_DIR;

std::string fresh_db(const std::string& tag) {
    const auto path = scratch_dir() / ("study-" + tag + ".db");
    for (const char* suffix : {"", "-wal", "-shm"})
        std::filesystem::remove(path.string() + suffix);
    return path.string();
}

// One recorded session on two_obstacles (a goal and a route): a pilot turns, speeds up and
// grows the zones for about two seconds, then the server stops. Returns its session id.
std::int64_t fly_session(const std::string& db, int variant) {
    ServerProcess server(
        {"--db", db, "--operator-token", kTestToken, "--scenario", "two_obstacles"});
    {
        WsClient pilot(server.port());
        become_pilot(pilot, "participant");
        for (int seq = 1; seq <= 12; ++seq) {
            const double angle = (seq % 3 == 0 ? -10.0 : 15.0) * (variant + 1);
            const double speed = seq % 4 == 0 ? 0.1 : 0.0;
            const double zones = seq == 6 ? 0.2 : 0.0;
            pilot.send_text(R"({"type":"command","seq":)" + std::to_string(seq) +
                            R"(,"d_angle_deg":)" + std::to_string(angle) + R"(,"d_speed":)" +
                            std::to_string(speed) + R"(,"d_zones":)" + std::to_string(zones) + "}");
            std::this_thread::sleep_for(150ms);
        }
    }
    EXPECT_EQ(WEXITSTATUS(server.stop(SIGTERM)), 0);
    db::SessionStore store(db);
    return store.list(0, 1).at(0).id;
}

// A command line's exit code and output (stdout and stderr).
CommandResult shell(const std::string& command) {
    CommandResult result;
    FILE* pipe = popen((command + " 2>&1").c_str(), "r");
    if (!pipe)
        return result;
    char chunk[4096];
    std::size_t n;
    while ((n = std::fread(chunk, 1, sizeof chunk, pipe)) > 0)
        result.output.append(chunk, n);
    const int status = pclose(pipe);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return result;
}

json parse_json_output(const CommandResult& result) {
    const auto start = result.output.find('{');
    if (start == std::string::npos)
        throw std::runtime_error("no JSON in: " + result.output);
    return json::parse(result.output.substr(start));
}

// `swarmpilot run` of the session's own scenario, seed and commands (a command recorded at tick
// T acted in the step to T: the script's tick T - 1), for as many ticks as it lasted.
json run_like(const std::string& db, std::int64_t id, const std::string& dir) {
    db::SessionStore store(db);
    const auto log = store.load(id);
    const std::string scenario = dir + "/scenario.json", script = dir + "/commands.jsonl";
    std::ofstream(scenario) << log->session.scenario_json;
    std::ofstream lines(script);
    for (const auto& c : log->commands) {
        lines << json{{"tick", c.tick - 1},
                      {"d_speed", c.command.d_speed},
                      {"d_zones", c.command.d_zones},
                      {"d_angle_deg", c.command.d_angle_deg}}
                     .dump()
              << "\n";
    }
    lines.close();
    const auto ran = run_swarmpilot("run --scenario " + scenario + " --seed " +
                                    std::to_string(log->session.seed) + " --ticks " +
                                    std::to_string(log->session.last_tick) +
                                    " --pilot script:" + script + " --out " + dir + "/run");
    EXPECT_EQ(ran.exit_code, 0) << ran.output;
    return json::parse(read_file(dir + "/run/metrics.json"));
}

}  // namespace

TEST(StudyData, ARecordedSessionsMeasuresEqualARunOfItsScenarioSeedAndCommands) {
    const auto db = fresh_db("measures");
    const auto id = fly_session(db, 0);
    const auto measured = run_swarmpilot("sessions --db " + db + " measures " + std::to_string(id));
    ASSERT_EQ(measured.exit_code, 0) << measured.output;
    json measures = parse_json_output(measured);
    EXPECT_EQ(measures["verified"], true);
    EXPECT_GE(measures["heading_commands"].get<int>(), 10)
        << "commands merged in a tick count once";
    EXPECT_GE(measures["speed_commands"].get<int>(), 2);
    EXPECT_EQ(measures["zone_commands"], 1);
    EXPECT_GT(measures["path_length_m"].get<double>(), 0.1);

    const json ran = run_like(db, id, fresh_temp_dir("study-run"));
    for (const auto& [key, value] : ran.items()) {
        if (key == "scenario" || key == "seed" || key == "pilot" || key == "failed_links")
            continue;  // what the run was asked, not what it measured
        ASSERT_TRUE(measures.contains(key)) << key;
        EXPECT_EQ(measures[key], value) << key;
    }
    EXPECT_EQ(measures["state_hash"], ran["state_hash"]);
}

TEST(StudyData, AStudysExportHasEveryTrialMeasuredAndReadsBackInPandasAsTheCodebookSays) {
    const auto db = fresh_db("export");
    const auto created =
        run_swarmpilot("study --db " + db + " create " + kSource + "/studies/fig6_links_down.json");
    ASSERT_EQ(created.exit_code, 0) << created.output;
    EXPECT_NE(created.output.find("created study 1 (fig6_links_down)"), std::string::npos)
        << created.output;
    EXPECT_NE(created.output.find("invitation token: "), std::string::npos);

    // Two participants, each with one trial flown and recorded, the first with its TLX.
    const std::int64_t flown[2] = {fly_session(db, 0), fly_session(db, 1)};
    {
        db::Database database(db);
        db::StudyStore studies(database);
        const auto study = *studies.study(1);
        const auto protocol = server::protocol_of(study);
        for (int k = 0; k < 2; ++k) {
            const auto p =
                server::admit_participant(studies, study, protocol, k == 0 ? "prolific-ana" : "");
            studies.consent(p.id, std::nullopt);
            const auto trial = studies.begin_trial(p.id, 1, study.protocol_hash);
            studies.set_trial_session(trial.id, flown[k]);
            studies.end_trial(trial.id, "done", "time_limit");
            if (k == 0) {
                const auto tlx = server::score_answers("nasa_tlx", protocol,
                                                       {{"mental", "55"},
                                                        {"physical", "10"},
                                                        {"temporal", "40"},
                                                        {"performance", "25"},
                                                        {"effort", "60"},
                                                        {"frustration", "35"}});
                studies.store_answers(p.id, "trial:" + std::to_string(trial.id), trial.id,
                                      "nasa_tlx", tlx.items);
            }
        }
    }
    const auto status = run_swarmpilot("study --db " + db + " status 1");
    ASSERT_EQ(status.exit_code, 0) << status.output;
    EXPECT_NE(status.output.find("prolific-ana: 1 of 5 trials done"), std::string::npos)
        << status.output;
    const auto listed = run_swarmpilot("study --db " + db + " list");
    EXPECT_NE(listed.output.find("fig6_links_down"), std::string::npos) << listed.output;

    const std::string out = fresh_temp_dir("study-export") + "/export";
    const auto exported = run_swarmpilot("study --db " + db + " export 1 --out " + out);
    ASSERT_EQ(exported.exit_code, 0) << exported.output;
    EXPECT_NE(exported.output.find("wrote 6 files"), std::string::npos) << exported.output;

    // The wide table's measures of a trial are its session's measures.
    const json first = parse_json_output(
        run_swarmpilot("sessions --db " + db + " measures " + std::to_string(flown[0])));
    const auto checked =
        shell("/usr/bin/python3 " + kSource + "/tests/peers/check_study_export.py " + out +
              " --trials 2 --answers 6 --session " + std::to_string(flown[0]) + " --mean-mu " +
              first["mean_mu"].dump() + " --robot-contacts " + first["robot_contacts"].dump());
    EXPECT_EQ(checked.exit_code, 0) << checked.output;

    // The report: per condition of the block, intervals as a table and four plots.
    const auto reported = run_swarmpilot("study --db " + db + " report 1 --out " + out + "-report");
    ASSERT_EQ(reported.exit_code, 0) << reported.output;
    const std::string html = read_file(out + "-report/index.html");
    std::size_t plots = 0;
    for (auto at = html.find("<svg"); at != std::string::npos; at = html.find("<svg", at + 1))
        ++plots;
    EXPECT_EQ(plots, 4u);
    EXPECT_NE(html.find("n = 1"), std::string::npos);
    EXPECT_NE(html.find("2 trial(s) done"), std::string::npos) << html.substr(0, 2000);
    EXPECT_EQ(html.find("<script"), std::string::npos) << "readable offline, no script";

    EXPECT_EQ(run_swarmpilot("study --db " + db + " status 7").exit_code, 2);
    const auto bad = run_swarmpilot("study --db " + db + " create " + kSource + "/README.md");
    EXPECT_EQ(bad.exit_code, 1) << bad.output;
}
