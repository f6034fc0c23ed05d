// `swarmpilot run` through the command line, as a user runs it.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "server_process.hpp"

using testing_support::fresh_temp_dir;
using testing_support::read_file;
using testing_support::run_swarmpilot;

TEST(RunCommand, WritesMetricsAndTrajectories) {
    const auto out = fresh_temp_dir("run");
    const auto r = run_swarmpilot("run --scenario zigzag --ticks 120 --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto metrics = nlohmann::json::parse(read_file(out + "/metrics.json"));
    for (const char* key :
         {"ticks", "sim_time", "robots", "goal_reached", "goal_tick", "robots_in_goal",
          "wall_contacts", "robot_contacts", "polarization", "angular_momentum", "mean_mu",
          "largest_group_fraction", "coverage_m2", "path_deviation_m", "state_hash"}) {
        EXPECT_TRUE(metrics.contains(key)) << key;
    }
    EXPECT_EQ(metrics["ticks"], 120);
    EXPECT_EQ(metrics["robots"], 10);
    EXPECT_EQ(metrics["state_hash"].get<std::string>().size(), 16u);
    std::ifstream csv(out + "/trajectories.csv");
    std::string header;
    std::getline(csv, header);
    EXPECT_EQ(header, "tick,robot,x,y,heading,speed,mu,link");
    int rows = 0;
    for (std::string line; std::getline(csv, line);)
        ++rows;
    EXPECT_EQ(rows, 121 * 10);  // ticks 0..120, 10 robots each
}

TEST(RunCommand, SameSeedIsByteIdenticalAndAnotherSeedDiffers) {
    const auto a = fresh_temp_dir("seed-a"), b = fresh_temp_dir("seed-b"),
               c = fresh_temp_dir("seed-c");
    ASSERT_EQ(
        run_swarmpilot("run --scenario two_obstacles --seed 5 --ticks 300 --out " + a).exit_code,
        0);
    ASSERT_EQ(run_swarmpilot("run --scenario two_obstacles --seed 5 --ticks 300 --threads 2 "
                             "--min-per-thread 1 --out " +
                             b)
                  .exit_code,
              0);
    ASSERT_EQ(
        run_swarmpilot("run --scenario two_obstacles --seed 6 --ticks 300 --out " + c).exit_code,
        0);
    const auto csv_a = read_file(a + "/trajectories.csv");
    EXPECT_GT(csv_a.size(), 10000u);
    EXPECT_EQ(csv_a, read_file(b + "/trajectories.csv"));
    EXPECT_NE(csv_a, read_file(c + "/trajectories.csv"));
    const auto hash = [](const std::string& dir) {
        return nlohmann::json::parse(read_file(dir + "/metrics.json"))["state_hash"];
    };
    EXPECT_EQ(hash(a), hash(b));
    EXPECT_NE(hash(a), hash(c));
}

TEST(RunCommand, UntilGoalStopsAtTheGoalOrTheLimit) {
    const auto out = fresh_temp_dir("until");
    const auto r =
        run_swarmpilot("run --scenario zigzag --until-goal --max-ticks 200 --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto metrics = nlohmann::json::parse(read_file(out + "/metrics.json"));
    EXPECT_EQ(metrics["ticks"], 200);  // an unsteered swarm does not get through the corridor
    EXPECT_EQ(metrics["goal_reached"], false);
    EXPECT_TRUE(metrics["goal_tick"].is_null());
}

TEST(RunCommand, BadScenarioIsAClearErrorAndWritesNothing) {
    const auto dir = fresh_temp_dir("bad");
    std::ofstream(dir + "/bad.json")
        << R"({"name": "b", "world": {"bounds": [0, 0, 10, 10]}, "swarm": {"count": 3, )"
           R"("spawn": {"box": [1, 1, 2, 2]}, "zones": {"zor": 1, "zoo": 2, "zoa": 1.5}}})";
    const auto r = run_swarmpilot("run --scenario " + dir + "/bad.json --out " + dir + "/out");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("swarm.zones.zoa: must be >= zoo (2), got 1.5"), std::string::npos)
        << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
    const auto missing = run_swarmpilot("run --scenario nowhere --out " + dir + "/out");
    EXPECT_EQ(missing.exit_code, 1);
    EXPECT_NE(missing.output.find("no such scenario file"), std::string::npos);
}

TEST(RunCommand, HelpAndUsageErrors) {
    const auto help = run_swarmpilot("--help");
    EXPECT_EQ(help.exit_code, 0);
    EXPECT_NE(help.output.find("serve"), std::string::npos);
    EXPECT_NE(help.output.find("run"), std::string::npos);
    const auto run_help = run_swarmpilot("run --help");
    EXPECT_EQ(run_help.exit_code, 0);
    EXPECT_NE(run_help.output.find("--until-goal"), std::string::npos);
    EXPECT_NE(run_swarmpilot("run").exit_code, 0);  // --scenario is required
    EXPECT_NE(run_swarmpilot("run --scenario zigzag --ticks 5 --until-goal").exit_code, 0);
}

// A scenario with the link model, run as a user runs it: a base of 4 m range in the spawn area
// reaches some robots directly, others through them, and none once the swarm has moved on; the
// same seed loses and delays the same packets on any thread count.
TEST(RunCommand, ALinkModelScenarioRunsAlikeOnAnyThreadCountAndWritesHops) {
    const auto dir = fresh_temp_dir("link-scenario");
    auto scenario = nlohmann::json::parse(
        read_file(std::string(SWARM_SOURCE_DIR) + "/sim/scenarios/zigzag.json"));
    scenario["control"]["link"] = nlohmann::json::parse(R"({
        "base": [20, 6], "range_m": 4,
        "loss": {"model": "gilbert_elliott", "loss_good": 0.05, "loss_bad": 0.8,
                 "good_to_bad": 0.05, "bad_to_good": 0.25},
        "uplink": {"latency_ms": 150, "jitter_ms": 60}, "downlink": {"latency_ms": 150},
        "relay": {"range_m": 3, "hop_latency_ms": 40}})");
    const std::string file = dir + "/linked.json";
    std::ofstream(file) << scenario.dump();
    auto run = [&](const std::string& out, const std::string& extra) {
        const auto r = run_swarmpilot("run --scenario " + file + " --pilot route --ticks 4000 " +
                                      "--csv-every 20 --out " + dir + "/" + out + " " + extra);
        EXPECT_EQ(r.exit_code, 0) << r.output;
        return read_file(dir + "/" + out + "/trajectories.csv");
    };
    const std::string one = run("one", ""), two = run("two", "--threads 2 --min-per-thread 1");
    EXPECT_EQ(one, two);
    EXPECT_NE(one, run("other", "--seed 2"));
    ASSERT_EQ(one.substr(0, one.find('\n')), "tick,robot,x,y,heading,speed,mu,link,hops");
    std::map<int, int> hops;  // hops -> rows
    std::istringstream lines(one.substr(one.find('\n') + 1));
    for (std::string line; std::getline(lines, line);)
        ++hops[std::stoi(line.substr(line.rfind(',') + 1))];
    EXPECT_GT(hops[0], 0);
    EXPECT_GT(hops[-1], 0) << "the swarm leaves the base behind";
    int relayed = 0;
    for (const auto& [h, rows] : hops)
        relayed += h > 0 ? rows : 0;
    EXPECT_GT(relayed, 0) << "some robots hear only through others";
}
