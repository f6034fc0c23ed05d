#include "sim/metrics.hpp"

#include "sim/headless_run.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "test_scenarios.hpp"

using sim::RobotState;
using sim::Vec2;

namespace {

RobotState at(double x, double y, double heading) {
    RobotState r;
    r.position = {x, y};
    r.heading = heading;
    return r;
}

}  // namespace

TEST(Metrics, PolarizationOfAlignedAndOpposedRobots) {
    const std::vector<RobotState> aligned = {at(0, 0, 0.3), at(5, 1, 0.3), at(2, 7, 0.3)};
    EXPECT_NEAR(sim::polarization(aligned), 1.0, 1e-12);
    const std::vector<RobotState> opposed = {at(0, 0, 0), at(1, 0, std::numbers::pi)};
    EXPECT_NEAR(sim::polarization(opposed), 0.0, 1e-12);
}

TEST(Metrics, AngularMomentumOfAMillAndOfAParallelGroup) {
    // Four robots on a circle, each heading counter-clockwise along it: m = 1.
    constexpr double h = std::numbers::pi / 2;
    const std::vector<RobotState> mill = {at(1, 0, h), at(0, 1, 2 * h), at(-1, 0, -h),
                                          at(0, -1, 0)};
    EXPECT_NEAR(sim::angular_momentum(mill), 1.0, 1e-12);
    EXPECT_NEAR(sim::polarization(mill), 0.0, 1e-12);
    const std::vector<RobotState> parallel = {at(1, 0, 0), at(0, 1, 0), at(-1, 0, 0), at(0, -1, 0)};
    EXPECT_NEAR(sim::angular_momentum(parallel), 0.0, 1e-12);
}

TEST(Metrics, LargestGroupFollowsZoaLinksTransitively) {
    const sim::ZoneRadii zones{0.5, 1.0, 2.0};
    // A chain 0-1-2 (1.5 m apart, linked) and a pair 3-4 far away, and a loner.
    const std::vector<RobotState> robots = {at(0, 0, 0),  at(1.5, 0, 0),  at(3, 0, 0),
                                            at(20, 0, 0), at(20.8, 0, 0), at(40, 40, 0)};
    EXPECT_NEAR(sim::largest_group_fraction(robots, zones), 3.0 / 6.0, 1e-12);
    auto shrunk = robots;
    for (auto& r : shrunk)
        r.zone_scale = 0.5;  // r_ZOA = 1 m: the chain breaks
    EXPECT_NEAR(sim::largest_group_fraction(shrunk, zones), 2.0 / 6.0, 1e-12);
}

TEST(Metrics, CoverageCountsEachCellOnce) {
    sim::CoverageMap coverage({0, 0, 10, 10}, 0.5);
    coverage.mark(std::vector<RobotState>{at(0.1, 0.1, 0), at(0.2, 0.2, 0), at(5.1, 5.1, 0)});
    EXPECT_DOUBLE_EQ(coverage.covered_m2(), 0.5);
    coverage.mark(std::vector<RobotState>{at(0.3, 0.3, 0)});
    EXPECT_DOUBLE_EQ(coverage.covered_m2(), 0.5);
}

TEST(Metrics, AGoalReachedAfterTheScenariosTimeLimitDoesNotCount) {
    const std::string text = R"({"name": "t", "world": {"bounds": [0, 0, 40, 10]},
        "swarm": {"count": 3, "spawn": {"box": [1, 4, 2, 6]}, "heading_deg": 0, "speed": 1,
                  "zones": {"zor": 0.5, "zoo": 1.0, "zoa": 3.0}},
        "sim": {"dt": 0.1}, "goal": {"box": [10, 0, 20, 10], "time_limit_s": LIMIT}})";
    const auto with_limit = [&](const std::string& limit) {
        std::string t = text;
        t.replace(t.find("LIMIT"), 5, limit);
        sim::Simulation simulation(sim::parse_scenario(t));
        return sim::run_headless(simulation, {0, true, 1000});
    };
    const auto in_time = with_limit("60");
    ASSERT_TRUE(in_time.goal_reached);  // about 9 s of driving east
    const auto late = with_limit("5");
    EXPECT_FALSE(late.goal_reached);
    EXPECT_EQ(late.ticks, 50u);  // --until-goal stops at the limit
    sim::Simulation fixed(
        sim::parse_scenario(std::string(text).replace(text.find("LIMIT"), 5, "5")));
    EXPECT_FALSE(sim::run_headless(fixed, {200, false, 0}).goal_reached);  // in the box, too late
    EXPECT_EQ(fixed.tick(), 200u);
}

TEST(Metrics, HeadlessRunReportsTheGoalAndTheLastQuarter) {
    auto scenario = sim::parse_scenario(R"({"name": "t", "world": {"bounds": [0, 0, 40, 10]},
        "swarm": {"count": 3, "spawn": {"box": [1, 4, 2, 6]}, "heading_deg": 0, "speed": 1,
                  "zones": {"zor": 0.5, "zoo": 1.0, "zoa": 3.0}},
        "route": [[1, 5, 1], [39, 5, 1]], "goal": {"box": [10, 0, 20, 10]}, "sim": {"dt": 0.1}})");
    sim::Simulation simulation(scenario);
    const auto report = sim::run_headless(simulation, {0, true, 1000});
    ASSERT_TRUE(report.goal_reached);
    EXPECT_EQ(report.goal_tick, report.ticks);
    EXPECT_EQ(report.robots_in_goal, 3);
    // About 9 m at 1 m/s and dt 0.1 until the last robot is past x = 10.
    EXPECT_GT(report.ticks, 70u);
    EXPECT_LT(report.ticks, 110u);
    EXPECT_GT(report.polarization, 0.9);
    // 1.51 m with solid robots and eq. 10 only on commanded ticks (below 1 m before): the three
    // robots' own steering is no longer damped between commands.
    EXPECT_LT(report.path_deviation_m, 2.0);
    EXPECT_GT(report.coverage_m2, 2.0);
    EXPECT_EQ(report.state_hash, simulation.state_hash());
}
