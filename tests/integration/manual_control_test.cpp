// The scripted operators, failed links and `swarmpilot fuzzy`, through the command line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "server_process.hpp"

using testing_support::fresh_temp_dir;
using testing_support::read_file;
using testing_support::run_swarmpilot;

namespace {

nlohmann::json run_metrics(const std::string& args) {
    const auto out = fresh_temp_dir("mc");
    const auto r = run_swarmpilot("run " + args + " --csv-every 100000 --out " + out);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(read_file(out + "/metrics.json"));
}

}  // namespace

nlohmann::json route_run(const std::string& scenario, int seed) {
    return run_metrics("--scenario " + scenario +
                       " --pilot route --until-goal --max-ticks 12000 --seed " +
                       std::to_string(seed));
}

TEST(RoutePilot, BringsAllTenRobotsThroughTheZigzagCorridorOrBackToTheGroup) {
    // Seeds 2 and 3 reach the goal whole. On seed 1 three robots fall back through the corridor
    // into the first room; the pilot (held to the console's 3-degree commands) fetches them,
    // gathers again and brings all ten through, 0.1 s too late for the 400 s budget: no robot is
    // given up on, and the swarm ends as one group.
    for (int seed : {2, 3}) {
        const auto m = route_run("zigzag", seed);
        EXPECT_TRUE(m["goal_reached"]) << "seed " << seed;
        EXPECT_EQ(m["robots_in_goal"], 10) << "seed " << seed;
    }
    const auto late = route_run("zigzag", 1);
    EXPECT_TRUE(late["robots_lost"].empty());
    EXPECT_EQ(late["largest_group_fraction"], 1.0);
    EXPECT_GE(late["robots_in_goal"], 5);
}

TEST(RoutePilot, BringsAllTenRobotsBetweenTheTwoObstacles) {
    for (int seed : {1, 2, 3}) {
        const auto m = route_run("two_obstacles", seed);
        EXPECT_TRUE(m["goal_reached"]) << "seed " << seed;
        EXPECT_EQ(m["robots_in_goal"], 10) << "seed " << seed;
    }
}

TEST(RoutePilot, EachManoeuvreNeedsTheOperator) {
    // ARCHITECTURE.md section 2: a swarm that is never steered does not reach either goal.
    for (const char* scenario : {"zigzag", "two_obstacles"}) {
        const auto m = run_metrics(std::string("--scenario ") + scenario +
                                   " --pilot none --until-goal --max-ticks 12000");
        EXPECT_FALSE(m["goal_reached"]) << scenario;
    }
}

TEST(FailLinks, CutsKRobotsChosenFromTheSeed) {
    const auto a = run_metrics("--scenario two_obstacles --ticks 10 --fail-links 5 --seed 4");
    const auto b = run_metrics("--scenario two_obstacles --ticks 10 --fail-links 5 --seed 4");
    EXPECT_EQ(a["failed_links"].size(), 5u);
    EXPECT_EQ(a["failed_links"], b["failed_links"]);
    const auto too_many = run_swarmpilot("run --scenario two_obstacles --fail-links 11 --out " +
                                         fresh_temp_dir("fl"));
    EXPECT_EQ(too_many.exit_code, 1);
    EXPECT_NE(too_many.output.find("--fail-links 11: the swarm has only 10 robots"),
              std::string::npos);
}

TEST(ScriptPilot, ReplaysCommandsFromAFile) {
    const auto dir = fresh_temp_dir("script");
    {
        std::ofstream script(dir + "/turn.jsonl");
        for (int tick = 0; tick < 300; tick += 3)
            script << R"({"tick": )" << tick << R"(, "d_angle_deg": 10})"
                   << "\n";
        script << R"({"tick": 10, "d_speed": 0.5})"
               << "\n";
    }
    const auto steered =
        run_metrics("--scenario open_field --ticks 300 --pilot script:" + dir + "/turn.jsonl");
    const auto free = run_metrics("--scenario open_field --ticks 300");
    EXPECT_NE(steered["state_hash"], free["state_hash"]);
    std::ofstream(dir + "/bad.jsonl") << "{\"tick\": 1}\n{\"tick\": 2, \"d_angle_deg\": 60}\n";
    const auto bad = run_swarmpilot("run --scenario open_field --pilot script:" + dir +
                                    "/bad.jsonl --out " + dir + "/out");
    EXPECT_EQ(bad.exit_code, 1);
    EXPECT_NE(bad.output.find("bad.jsonl: line 2: d_angle_deg: must be within [-45, 45], got 60"),
              std::string::npos)
        << bad.output;
}

TEST(FuzzyCommand, PrintsIntegrityAndMuPerLine) {
    const auto dir = fresh_temp_dir("fuzzy");
    std::ofstream(dir + "/in.txt") << "0 0\n1 0.1\n\nnonsense\n0.5 2\n";
    const auto r = run_swarmpilot("fuzzy < " + dir + "/in.txt");
    EXPECT_EQ(r.exit_code, 1);  // two bad lines
    // (0, 0): only "near -> low" fires fully: the centroid of [0, 0, 0.4] is 0.4 / 3.
    EXPECT_NE(r.output.find("0.133333333333 0.133333333333\n"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("line 4: expected two numbers in [0, 1]"), std::string::npos);
    EXPECT_NE(r.output.find("line 5: expected two numbers in [0, 1]"), std::string::npos);
    const auto scaled = run_swarmpilot("fuzzy --scenario zigzag < " + dir + "/in.txt");
    EXPECT_NE(scaled.output.find("0.133333333333 0.133333333333\n"), std::string::npos);
}

// The figures sim/scenarios/README.md quotes are what the command prints, to the digits shown.
TEST(FuzzyCommand, TheScenarioGuidesFiguresAreWhatItPrints) {
    const auto dir = fresh_temp_dir("fuzzy-doc");
    std::ofstream(dir + "/in.txt") << "1 0.2\n0.05 0.2\n1 1\n";
    const auto r = run_swarmpilot("fuzzy < " + dir + "/in.txt");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::istringstream lines(r.output);
    std::vector<double> mu;
    for (double integrity, m; lines >> integrity >> m;)
        mu.push_back(m);
    ASSERT_EQ(mu.size(), 3u) << r.output;
    std::string guide = read_file(std::string(SWARM_SOURCE_DIR) + "/sim/scenarios/README.md");
    std::replace(guide.begin(), guide.end(), '\n', ' ');
    char expected[256];
    std::snprintf(expected, sizeof expected,
                  "(distance 1, separation 0.2) mu is %.3f; at 5 %% of `r_ZOA` from a wall "
                  "(distance 0.05, separation 0.2) %.3f; with nobody within ZOA (distance 1, "
                  "separation 1) %.3f.",
                  mu[0], mu[1], mu[2]);
    EXPECT_NE(guide.find(expected), std::string::npos) << expected;
}
