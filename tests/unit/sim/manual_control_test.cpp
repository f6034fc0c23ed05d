// Eq. 6-10 through the simulation, merging, validation, and link failures.
#include <gtest/gtest.h>

#include <algorithm>

#include "sim/headless_run.hpp"
#include "sim/metrics.hpp"
#include "sim/simulation.hpp"
#include "test_scenarios.hpp"

namespace {

// One robot alone in a big room, zones too small to see walls: only the command acts.
sim::Scenario lone_robot(const std::string& extra = "") {
    return sim::parse_scenario(R"({"name": "lone", "world": {"bounds": [0, 0, 1000, 1000]},
        "swarm": {"count": 1, "spawn": {"box": [499, 499, 501, 501]}, "heading_deg": 0,
                  "speed": 1.0, "min_speed": 0.2, "max_speed": 1.5, "zone_scale": [0.5, 2],
                  "zones": {"zor": 0.2, "zoo": 0.3, "zoa": 0.4}}, "sim": {"dt": 0.1})" +
                               extra + "}");
}

}  // namespace

TEST(ManualControl, Eq6SpeedChangesByTheFractionAndStaysInLimits) {
    sim::Simulation s(lone_robot());
    s.step({0.02, 0, 0});
    EXPECT_DOUBLE_EQ(s.robots()[0].speed, 1.0 * 1.02);
    s.step({-0.5, 0, 0});
    EXPECT_DOUBLE_EQ(s.robots()[0].speed, 1.02 * 0.5);
    for (int k = 0; k < 10; ++k)
        s.step({-0.5, 0, 0});
    EXPECT_DOUBLE_EQ(s.robots()[0].speed, 0.2);  // min_speed
    for (int k = 0; k < 20; ++k)
        s.step({0.5, 0, 0});
    EXPECT_DOUBLE_EQ(s.robots()[0].speed, 1.5);  // max_speed
}

TEST(ManualControl, Eq7to9AllRadiiScaleTogetherWithinLimits) {
    sim::Simulation s(lone_robot());
    s.step({0, -0.05, 0});
    EXPECT_DOUBLE_EQ(s.robots()[0].zone_scale, 0.95);
    s.step({0, 0.1, 0});
    EXPECT_DOUBLE_EQ(s.robots()[0].zone_scale, 0.95 * 1.1);
    for (int k = 0; k < 30; ++k)
        s.step({0, -0.2, 0});
    EXPECT_DOUBLE_EQ(s.robots()[0].zone_scale, 0.5);
}

TEST(ManualControl, Eq10TheCommandIsWeighedByMuOnce) {
    sim::Simulation s(lone_robot());
    s.step({0, 0, 10.0});
    const sim::RobotDecision d = s.decisions()[0];  // a copy: the next step overwrites it
    EXPECT_EQ(d.alpha_s, 0.0);  // alone, nothing in the zones: the swarm model says go straight
    EXPECT_GT(d.mu, 0.0);
    EXPECT_NEAR(d.alpha, d.mu * sim::deg_to_rad(10.0) / (1.0 + d.mu), 1e-15);
    EXPECT_NEAR(s.robots()[0].heading, d.alpha, 1e-15);
    s.step();  // no command: no further turn
    EXPECT_NEAR(s.robots()[0].heading, d.alpha, 1e-15);
}

TEST(ManualControl, WithMuMaxZeroTheModelIsThePureSwarm) {
    sim::Simulation s(lone_robot(R"(, "fuzzy": {"mu_max": 0})"));
    s.step({0, 0, 30.0});
    EXPECT_EQ(s.robots()[0].heading, 0.0);
}

TEST(ManualControl, MergingAddsAnglesAndMultipliesFactors) {
    const auto m = sim::merge_commands({0.1, -0.2, 10}, {0.1, 0.5, -4});
    EXPECT_DOUBLE_EQ(m.d_speed, 1.1 * 1.1 - 1.0);
    EXPECT_DOUBLE_EQ(m.d_zones, 0.8 * 1.5 - 1.0);
    EXPECT_DOUBLE_EQ(m.d_angle_deg, 6);
    // Applying the merge equals applying both factors.
    sim::Simulation merged(lone_robot());
    merged.step(sim::merge_commands({0.1, 0, 0}, {-0.3, 0, 0}));
    EXPECT_NEAR(merged.robots()[0].speed, 1.0 * 1.1 * 0.7, 1e-15);
}

TEST(ManualControl, ValidationRejectsAndNamesTheField) {
    EXPECT_EQ(sim::validate_command({0.02, -0.05, -3}), "");
    EXPECT_EQ(sim::validate_command({0.99, -0.99, 45}), "");
    EXPECT_EQ(sim::validate_command({1.0, 0, 0}), "d_speed: must be within (-1, 1), got 1");
    EXPECT_EQ(sim::validate_command({-1.0, 0, 0}), "d_speed: must be within (-1, 1), got -1");
    EXPECT_EQ(sim::validate_command({0, 1.5, 0}), "d_zones: must be within (-1, 1), got 1.5");
    EXPECT_EQ(sim::validate_command({0, 0, 45.5}),
              "d_angle_deg: must be within [-45, 45], got 45.5");
    EXPECT_EQ(sim::validate_command({NAN, 0, 0}), "d_speed: must be finite");
    EXPECT_EQ(sim::validate_command({0, INFINITY, 0}), "d_zones: must be finite");
    EXPECT_EQ(sim::validate_command({0, 0, -INFINITY}), "d_angle_deg: must be finite");
}

TEST(ManualControl, AFailedLinkLosesEveryChannelByDefault) {
    // A dead radio: no angle, no speed, no zones.
    sim::Simulation dead(lone_robot(R"(, "control": {"failed_links": [0]})"));
    dead.step({0.1, 0.1, 20});
    EXPECT_EQ(dead.robots()[0].heading, 0.0);
    EXPECT_DOUBLE_EQ(dead.robots()[0].speed, 1.0);
    EXPECT_DOUBLE_EQ(dead.robots()[0].zone_scale, 1.0);
    ASSERT_TRUE(dead.set_link(0, true));  // restored at run time
    dead.step({0.1, 0.1, 20});
    EXPECT_GT(dead.robots()[0].heading, 0.0);
    EXPECT_DOUBLE_EQ(dead.robots()[0].speed, 1.1);
    EXPECT_DOUBLE_EQ(dead.robots()[0].zone_scale, 1.1);
}

TEST(ManualControl, ThePapersAngleOnlyFailureStillObeysSpeedAndZones) {
    sim::Simulation angle_only(
        lone_robot(R"(, "control": {"failed_links": [0], "lost_channels": ["angle"]})"));
    angle_only.step({0.1, 0.1, 20});
    EXPECT_EQ(angle_only.robots()[0].heading, 0.0);       // no d_angle
    EXPECT_DOUBLE_EQ(angle_only.robots()[0].speed, 1.1);  // speed and zones still arrive
    EXPECT_DOUBLE_EQ(angle_only.robots()[0].zone_scale, 1.1);
    sim::Simulation speed_lost(
        lone_robot(R"(, "control": {"failed_links": [0], "lost_channels": ["angle", "speed"]})"));
    speed_lost.step({0.1, 0.1, 20});
    EXPECT_DOUBLE_EQ(speed_lost.robots()[0].speed, 1.0);
    EXPECT_DOUBLE_EQ(speed_lost.robots()[0].zone_scale, 1.1);
}

TEST(ManualControl, NoCommandTurnsARobotFasterThanItsTurningRate) {
    // 20 degrees a command against 4 degrees a tick (120 deg/s at 30 Hz), every tick, in the
    // corridor world where the swarm's own steering and the walls add their own turns.
    sim::Simulation s(sim::load_scenario("zigzag"));
    const double max_turn = sim::deg_to_rad(s.scenario().swarm.turn_rate_deg_s) * s.scenario().dt;
    int clamped = 0;
    for (int t = 0; t < 600; ++t) {
        std::vector<double> before;
        for (const auto& r : s.robots())
            before.push_back(r.heading);
        s.step({0, 0, t % 200 < 100 ? 20.0 : -20.0});
        for (std::size_t i = 0; i < before.size(); ++i) {
            const double turn = std::abs(sim::wrap_angle(s.robots()[i].heading - before[i]));
            ASSERT_LE(turn, max_turn + 1e-12) << "robot " << i << " at tick " << t;
            clamped += turn > max_turn - 1e-12;
        }
    }
    EXPECT_GT(clamped, 1000);  // the limit was reached, not merely never approached
}

TEST(ManualControl, WithoutCommandsFailedLinksChangeNothing) {
    // Eq. 10 acts only on a tick with an angle command: 9 failed links and none move alike.
    sim::Scenario none = sim::load_scenario("two_obstacles");
    sim::Scenario nine = none;
    nine.control.failed_links = sim::pick_robots(nine.seed, nine.swarm.count, 9);
    sim::Simulation a(none), b(nine);
    for (int t = 0; t < 900; ++t) {
        // Commands without an angle reach only the connected robots: none are sent here.
        a.step();
        b.step();
        for (std::size_t i = 0; i < a.robots().size(); ++i) {
            ASSERT_EQ(a.robots()[i].position, b.robots()[i].position) << i << " at " << t;
            ASSERT_EQ(a.robots()[i].heading, b.robots()[i].heading) << i << " at " << t;
        }
    }
    EXPECT_NE(a.state_hash(), b.state_hash());  // the link flags are part of the state
}

TEST(ManualControl, AFailedLinkNeverTurnsByTheCommandYetStaysWithTheSwarm) {
    sim::Scenario scenario = test_scenarios::open_square(10, 60.0, 3);
    scenario.swarm.spawn = {25, 25, 32, 32};
    scenario.control.failed_links = {4};
    sim::Simulation s(scenario);
    for (int t = 0; t < 3000; ++t) {
        const sim::ManualCommand turn{0, 0, (t / 300) % 2 == 0 ? 8.0 : -8.0};
        s.step(turn);
        // The failed robot steered by alpha_s alone, whatever the command; a connected one by
        // eq. 10, clamped to the turning rate.
        ASSERT_EQ(s.decisions()[4].alpha, s.decisions()[4].alpha_s) << t;
        const sim::RobotDecision& d = s.decisions()[3];
        const double max_turn = sim::deg_to_rad(scenario.swarm.turn_rate_deg_s) * scenario.dt;
        ASSERT_EQ(d.alpha,
                  std::clamp(sim::final_angle(d.alpha_s, d.mu, sim::deg_to_rad(turn.d_angle_deg)),
                             -max_turn, max_turn))
            << t;
    }
    const auto c = sim::centroid(s.robots());
    EXPECT_LT((s.robots()[4].position - c).norm(), scenario.swarm.zones.zoa);
    EXPECT_EQ(sim::largest_group_fraction(s.robots(), scenario.swarm.zones), 1.0);
}

TEST(ManualControl, PickRobotsIsSeededDistinctAndNested) {
    const auto five = sim::pick_robots(7, 10, 5);
    EXPECT_EQ(five.size(), 5u);
    EXPECT_EQ(five, sim::pick_robots(7, 10, 5));
    EXPECT_NE(five, sim::pick_robots(8, 10, 5));
    const auto eight = sim::pick_robots(7, 10, 8);
    for (int r : five)
        EXPECT_NE(std::find(eight.begin(), eight.end(), r), eight.end());
    EXPECT_EQ(sim::pick_robots(7, 10, 10).size(), 10u);
}
