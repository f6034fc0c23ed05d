// The route pilot (sim/route_pilot.hpp) through `swarmpilot run`, read back from the files the run
// writes: it fetches a robot left behind and gathers the swarm before the corridor, steers the
// main group of a split swarm, never sends more than the console can, and every robot contact
// is explained.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>

#include "csv_table.hpp"
#include "server_process.hpp"

using testing_support::CsvRow;
using testing_support::fresh_temp_dir;
using testing_support::read_csv;
using testing_support::read_file;
using testing_support::run_swarmpilot;

namespace {

struct PilotedRun {
    nlohmann::json metrics;
    std::vector<CsvRow> pilot, trajectories, contacts;
};

PilotedRun run_route_pilot(const std::string& args) {
    const auto out = fresh_temp_dir("route");
    const auto r = run_swarmpilot("run --pilot route --until-goal --max-ticks 12000 " + args +
                                  " --out " + out);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("pilot.csv"), std::string::npos) << r.output;
    return {nlohmann::json::parse(read_file(out + "/metrics.json")), read_csv(out + "/pilot.csv"),
            read_csv(out + "/trajectories.csv"), read_csv(out + "/contacts.csv")};
}

double number(const CsvRow& row, const std::string& column) {
    return std::stod(row.at(column));
}

// Robot positions at each tick of trajectories.csv, by robot index.
std::map<std::uint64_t, std::vector<std::pair<double, double>>> positions_by_tick(
    const std::vector<CsvRow>& trajectories) {
    std::map<std::uint64_t, std::vector<std::pair<double, double>>> at;
    for (const auto& row : trajectories)
        at[std::stoull(row.at("tick"))].emplace_back(number(row, "x"), number(row, "y"));
    return at;
}

// The largest sets of robots linked within `link` m (chains included; several on a tie), by
// brute force.
std::vector<std::vector<std::size_t>> largest_groups(
    const std::vector<std::pair<double, double>>& p, double link) {
    std::vector<std::size_t> label(p.size());
    std::iota(label.begin(), label.end(), 0u);
    for (bool changed = true; changed;) {
        changed = false;
        for (std::size_t i = 0; i < p.size(); ++i) {
            for (std::size_t j = 0; j < p.size(); ++j) {
                if (std::hypot(p[i].first - p[j].first, p[i].second - p[j].second) < link &&
                    label[j] < label[i]) {
                    label[i] = label[j];
                    changed = true;
                }
            }
        }
    }
    std::map<std::size_t, std::vector<std::size_t>> groups;
    for (std::size_t i = 0; i < p.size(); ++i)
        groups[label[i]].push_back(i);
    std::vector<std::vector<std::size_t>> best;
    for (const auto& [root, members] : groups) {
        if (!best.empty() && members.size() < best.front().size())
            continue;
        if (!best.empty() && members.size() > best.front().size())
            best.clear();
        best.push_back(members);
    }
    return best;
}

std::pair<double, double> centroid_of(const std::vector<std::pair<double, double>>& p,
                                      const std::vector<std::size_t>& members) {
    double x = 0, y = 0;
    for (std::size_t i : members) {
        x += p[i].first / static_cast<double>(members.size());
        y += p[i].second / static_cast<double>(members.size());
    }
    return {x, y};
}

// zigzag with nine robots near the corridor's entrance and robot 9 15 m behind them.
std::string straggler_scenario() {
    auto scenario = nlohmann::json::parse(
        read_file(std::string(SWARM_SOURCE_DIR) + "/sim/scenarios/zigzag.json"));
    nlohmann::json points = nlohmann::json::array();
    for (int k = 0; k < 9; ++k)
        points.push_back({19.4 + 0.6 * (k % 3), 16.4 + 0.6 * (k / 3)});
    points.push_back({20.0, 2.0});
    scenario["name"] = "zigzag_straggler";
    scenario["swarm"]["spawn"] = {{"points", points}};
    const auto path = fresh_temp_dir("straggler") + "/straggler.json";
    std::ofstream(path) << scenario.dump();
    return path;
}

void expect_within_console_limits(const std::vector<CsvRow>& pilot) {
    ASSERT_FALSE(pilot.empty());
    std::uint64_t last = 0;
    bool first = true;
    for (const auto& row : pilot) {
        const auto tick = std::stoull(row.at("tick"));
        if (!first) {
            // The console's 15 Hz at 30 ticks a second: at most one command every 2 ticks.
            EXPECT_GE(tick, last + 2) << "tick " << tick;
        }
        first = false;
        last = tick;
        EXPECT_LE(std::abs(number(row, "d_angle_deg")), 3.0) << "tick " << tick;
        EXPECT_LE(std::abs(number(row, "d_speed")), 0.03 + 1e-12) << "tick " << tick;
        EXPECT_LE(std::abs(number(row, "d_zones")), 0.03 + 1e-12) << "tick " << tick;
    }
}

}  // namespace

TEST(RoutePilot, FetchesARobotFifteenMetresBehindAndGathersBeforeTheCorridor) {
    const auto run = run_route_pilot("--scenario " + straggler_scenario() + " --seed 1");
    const auto start = positions_by_tick(run.trajectories).at(0);
    double cx = 0, cy = 0;
    for (int k = 0; k < 9; ++k) {
        cx += start[k].first / 9;
        cy += start[k].second / 9;
    }
    ASSERT_GE(std::hypot(start[9].first - cx, start[9].second - cy), 15.0);
    // Into the corridor only once the whole swarm was gathered, and after going back for robot 9.
    bool fetched = false, gathered_whole = false;
    std::size_t k = 0;
    for (; k < run.pilot.size() && number(run.pilot[k], "group_y") <= 20.0; ++k) {
        fetched = fetched || run.pilot[k].at("mode") == "fetch";
        gathered_whole = gathered_whole || (run.pilot[k].at("mode") == "gather" &&
                                            run.pilot[k].at("group_size") == "10");
    }
    ASSERT_LT(k, run.pilot.size()) << "the group never entered the corridor";
    EXPECT_TRUE(fetched);
    EXPECT_TRUE(gathered_whole);
    EXPECT_EQ(run.pilot[k].at("group_size"), "10");
    EXPECT_TRUE(run.metrics["goal_reached"]);
    EXPECT_EQ(run.metrics["robots_in_goal"], 10);
    EXPECT_TRUE(run.metrics["robots_lost"].empty());
    expect_within_console_limits(run.pilot);
}

TEST(RoutePilot, SteersTheMainGroupWhenTheSwarmSplits) {
    // zigzag seed 2 splits in the corridor (down to 6 robots in the main group) and still
    // reaches the goal.
    const auto run = run_route_pilot("--scenario zigzag --seed 2");
    const auto at = positions_by_tick(run.trajectories);
    int split_rows = 0, far_from_all = 0;
    std::vector<std::size_t> everyone;
    for (const auto& row : run.pilot) {
        const auto& p = at.at(std::stoull(row.at("tick")));
        const auto groups = largest_groups(p, number(row, "link_m"));
        ASSERT_EQ(std::to_string(groups.front().size()), row.at("group_size"))
            << "tick " << row.at("tick");
        if (groups.front().size() == p.size())
            continue;
        ++split_rows;
        everyone.resize(p.size());
        std::iota(everyone.begin(), everyone.end(), 0u);
        const auto [ax, ay] = centroid_of(p, everyone);
        // The main group's centroid: that of the largest group (of one of them on a tie).
        bool matched = false;
        for (const auto& group : groups) {
            const auto [gx, gy] = centroid_of(p, group);
            if (std::hypot(number(row, "group_x") - gx, number(row, "group_y") - gy) < 1e-6) {
                matched = true;
                far_from_all += std::hypot(gx - ax, gy - ay) > 1.0;
            }
        }
        EXPECT_TRUE(matched) << "tick " << row.at("tick");
    }
    EXPECT_GT(split_rows, 100);
    EXPECT_GT(far_from_all, 10) << "the split never moved the whole swarm's centroid away";
    EXPECT_TRUE(run.metrics["goal_reached"]);
    expect_within_console_limits(run.pilot);
}

TEST(RoutePilot, NeverSendsMoreThanTheConsoleCanWithLinksDown) {
    const auto run = run_route_pilot("--scenario two_obstacles --seed 3 --fail-links 9");
    expect_within_console_limits(run.pilot);
}

TEST(RunContacts, EachContactHasOneCauseAndTheCausesAddUpToTheCount) {
    const auto run = run_route_pilot("--scenario zigzag --seed 3 --csv-every 1000");
    const std::uint64_t contacts = run.metrics["robot_contacts"];
    ASSERT_GT(contacts, 20u);
    std::uint64_t by_cause = 0;
    for (const auto& [cause, n] : run.metrics["robot_contacts_by_cause"].items())
        by_cause += n.get<std::uint64_t>();
    EXPECT_EQ(by_cause, contacts);
    ASSERT_EQ(run.contacts.size(), contacts);
    std::set<std::string> causes;
    for (const auto& c : run.contacts) {
        // The first cause that holds, from the two robots' rules and commands.
        const bool obstacle = c.at("rule_a") == "obstacle" || c.at("rule_b") == "obstacle";
        const bool command = c.at("commanded_a") == "1" || c.at("commanded_b") == "1";
        const bool aligns = c.at("rule_a") == "orientation/attraction" ||
                            c.at("rule_b") == "orientation/attraction";
        const bool repels = c.at("rule_a") == "repulsion" || c.at("rule_b") == "repulsion";
        const std::string expected = obstacle  ? "obstacle"
                                     : command ? "command"
                                     : aligns  ? "orientation/attraction"
                                     : repels  ? "repulsion"
                                               : "none";
        EXPECT_EQ(c.at("cause"), expected) << "tick " << c.at("tick");
        EXPECT_LT(std::stoi(c.at("robot_a")), std::stoi(c.at("robot_b")));
        causes.insert(c.at("cause"));
    }
    EXPECT_GE(causes.size(), 2u) << "one cause for every contact explains nothing";
}
