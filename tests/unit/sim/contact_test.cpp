// Robots are solid: no two end a tick overlapping, however they are crowded, and no push from a
// crowd takes one through a wall.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/simulation.hpp"
#include "sim/worker_pool.hpp"
#include "test_scenarios.hpp"

using sim::Vec2;

namespace {

// The allowed overlap: robots may end a tick at most this much closer than two radii.
constexpr double kTolerance = 0.01;

// The smallest centre distance between any two robots (all pairs: the reference, not the grid).
double closest_pair(std::span<const sim::RobotState> robots) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < robots.size(); ++i) {
        for (std::size_t j = i + 1; j < robots.size(); ++j)
            best = std::min(best, (robots[i].position - robots[j].position).norm());
    }
    return best;
}

// 300 robots in a 12 m box with random headings: about one robot per 0.5 m2.
sim::Scenario dense_crowd(std::uint64_t seed = 7) {
    return test_scenarios::open_square(300, 12.0, seed, R"(, "speed": 1.0, "max_speed": 2.0)");
}

// Robots driven into the lower left corner of a small box by a crowd behind them.
sim::Scenario corner_press() {
    return sim::parse_scenario(R"({"name": "press", "world": {"bounds": [0, 0, 8, 8],
        "walls": [[0, 3, 3, 0]]},
        "swarm": {"count": 120, "spawn": {"box": [3, 3, 7.8, 7.8]}, "heading_deg": 225,
                  "speed": 2.0, "max_speed": 2.0, "turn_rate_deg_s": 5,
                  "zones": {"zor": 0.05, "zoo": 0.06, "zoa": 0.07}}})");
}

}  // namespace

TEST(Contacts, ADenseCrowdNeverOverlapsAtAnyTick) {
    sim::Simulation simulation(dense_crowd());
    const double radius = simulation.scenario().swarm.robot_radius;
    double worst = closest_pair(simulation.robots());
    std::uint64_t touching_ticks = 0;
    for (int t = 0; t < 300; ++t) {
        simulation.step({0, 0, t % 20 == 0 ? 15.0 : 0.0});
        const double closest = closest_pair(simulation.robots());
        ASSERT_GE(closest, 2 * radius - kTolerance) << "at tick " << t;
        worst = std::min(worst, closest);
        for (const auto& r : simulation.robots())
            touching_ticks += r.touching_robot;
    }
    EXPECT_LT(worst, 2 * radius + 0.002);  // they did press together: the check was tested
    EXPECT_GT(simulation.contacts().robot, 0u);
    EXPECT_GT(touching_ticks, 0u);
}

TEST(Contacts, TheResultIsTheSameOnOneAndTwoThreads) {
    sim::WorkerPool pool(2, 1);  // every range split, however small
    ASSERT_EQ(pool.threads(), 2) << "this test needs a machine with two cores";
    sim::Simulation one(dense_crowd(3)), two(dense_crowd(3), {pool.parallel_for()});
    for (int t = 0; t < 200; ++t) {
        one.step({0, 0, t % 10 == 0 ? -10.0 : 0.0});
        two.step({0, 0, t % 10 == 0 ? -10.0 : 0.0});
    }
    EXPECT_EQ(one.state_hash(), two.state_hash());
    EXPECT_EQ(one.contacts().robot, two.contacts().robot);
}

TEST(Contacts, TheOutcomeDoesNotDependOnRobotOrder) {
    // The same crowd with its robots numbered in reverse: every robot ends where its twin does
    // (to rounding: sums over neighbours run in another order), as a Jacobi solver promises and
    // a robot-by-robot one would not.
    sim::Simulation forward(dense_crowd(5));
    for (int t = 0; t < 20; ++t)
        forward.step();
    sim::Simulation reversed(dense_crowd(5));
    sim::SimulationState state = forward.state();
    std::reverse(state.robots.begin(), state.robots.end());
    ASSERT_TRUE(reversed.restore(state));
    for (int t = 0; t < 3; ++t) {
        forward.step();
        reversed.step();
    }
    const auto a = forward.robots(), b = reversed.robots();
    for (std::size_t i = 0; i < a.size(); ++i)
        EXPECT_LT((a[i].position - b[a.size() - 1 - i].position).norm(), 1e-9) << i;
}

TEST(Contacts, ACrowdPressedIntoACornerNeverCrossesAWall) {
    sim::Simulation simulation(corner_press());
    const double radius = simulation.scenario().swarm.robot_radius;
    const sim::World& world = simulation.world();
    for (int t = 0; t < 600; ++t) {
        simulation.step();
        for (std::size_t i = 0; i < simulation.robots().size(); ++i) {
            const Vec2 p = simulation.robots()[i].position;
            // Inside the bounds, on the upper side of the diagonal wall, clear of every wall.
            ASSERT_TRUE(p.x() >= radius - 1e-6 && p.y() >= radius - 1e-6 && p.x() <= 8 - radius &&
                        p.y() <= 8 - radius)
                << "robot " << i << " left the box at tick " << t;
            ASSERT_GT(p.x() + p.y(), 3.0) << "robot " << i << " crossed the diagonal at tick " << t;
            ASSERT_FALSE(world.nearest_wall_point(p, radius - 1e-6))
                << "robot " << i << " overlaps a wall at tick " << t;
        }
        ASSERT_GE(closest_pair(simulation.robots()), 2 * radius - kTolerance) << "tick " << t;
    }
    std::uint64_t on_wall = 0;
    for (const auto& r : simulation.robots())
        on_wall += r.touching_wall;
    EXPECT_GT(on_wall, 10u);  // a crowd really is pressed against the walls
}

TEST(Contacts, APairIsCountedOnceWhenItBeginsTouching) {
    // Two robots head-on: one contact, however long they stay pressed together.
    auto scenario = sim::parse_scenario(R"({"name": "t", "world": {"bounds": [0, 0, 20, 20]},
        "swarm": {"count": 2, "spawn": {"box": [5, 10, 15, 10.0001]}, "heading_deg": 0,
                  "speed": 1, "turn_rate_deg_s": 1,
                  "zones": {"zor": 0.01, "zoo": 0.02, "zoa": 0.03}}})");
    sim::Simulation simulation(scenario);
    ASSERT_TRUE(simulation.restore([&] {
        sim::SimulationState s = simulation.state();
        s.robots[0].position = {8, 10};
        s.robots[1].position = {12, 10};
        s.robots[1].heading = std::numbers::pi;
        return s;
    }()));
    for (int t = 0; t < 150; ++t)
        simulation.step();
    EXPECT_EQ(simulation.contacts().robot, 1u);
    EXPECT_TRUE(simulation.robots()[0].touching_robot);
    EXPECT_TRUE(simulation.robots()[1].touching_robot);
    EXPECT_NEAR((simulation.robots()[0].position - simulation.robots()[1].position).norm(), 0.3,
                0.002);
}

TEST(Contacts, SpawningRefusesABoxWithoutRoomForSolidRobots) {
    // 100 robots of 0.15 m radius do not fit in a 1 m square.
    auto scenario = test_scenarios::open_square(100, 30.0);
    scenario.swarm.spawn = {10, 10, 11, 11};
    try {
        sim::Simulation simulation(scenario);
        FAIL() << "spawned overlapping robots";
    } catch (const sim::ScenarioError& e) {
        EXPECT_NE(std::string(e.what()).find("swarm.spawn.box"), std::string::npos) << e.what();
    }
}

// Later rounds of the solver re-examine only the robots a push can have changed. The state hash
// below was computed by the solver that re-examined every robot in every round (main at 7cbef62,
// `swarmpilot run --ticks 300` of this scenario): the shortcut must not change a bit.
TEST(Contacts, ReexaminingOnlyWhatAPushCanChangeGivesTheFullPassesResult) {
    sim::Simulation simulation(sim::parse_scenario(R"({"name": "packed",
        "world": {"bounds": [0, 0, 60, 60]},
        "swarm": {"count": 400, "spawn": {"box": [20, 20, 29, 29]}, "heading_deg": "random",
                  "speed": 1.0, "min_speed": 0.1, "max_speed": 3.0, "robot_radius": 0.15,
                  "zones": {"zor": 0.5, "zoo": 1.0, "zoa": 3.0}, "zone_scale": [0.4, 2.5],
                  "turn_rate_deg_s": 120, "fov_deg": 360, "noise_rad": 0.1},
        "sim": {"dt": 0.0333333333333333, "seed": 1}})"));
    for (int t = 0; t < 300; ++t)
        simulation.step();
    EXPECT_EQ(simulation.state().contacts.robot, 1756u);
    EXPECT_EQ(simulation.state_hash(), 0x6e0c19311c750128u);
}
