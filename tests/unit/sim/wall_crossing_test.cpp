// No robot ever passes through a wall: 1,000 robots at max_speed with random headings for 10,000
// ticks in the zigzag world, every move checked against every wall segment.
#include <gtest/gtest.h>

#include "sim/simulation.hpp"

using sim::Vec2;

namespace {

// Proper intersection of segments p0-p1 and s (touching counts as crossing: stricter).
bool segments_cross(const Vec2& p0, const Vec2& p1, const sim::Segment& s) {
    auto side = [](const Vec2& a, const Vec2& b, const Vec2& c) {
        return sim::cross(b - a, c - a);
    };
    const double d1 = side(s.a, s.b, p0), d2 = side(s.a, s.b, p1);
    const double d3 = side(p0, p1, s.a), d4 = side(p0, p1, s.b);
    return ((d1 > 0) != (d2 > 0) || d1 == 0 || d2 == 0) && ((d3 > 0) != (d4 > 0));
}

// Steps `ticks` times, asserting after every move that no robot crossed or overlaps a wall.
// Returns how many robot-moves there were.
std::uint64_t moves_without_crossing(const sim::Scenario& scenario, int ticks,
                                     std::uint64_t* wall_contacts) {
    sim::Simulation simulation(scenario);
    const auto& segments = simulation.world().segments();
    const double radius = scenario.swarm.robot_radius;
    std::vector<Vec2> before(simulation.robots().size());
    std::uint64_t moves = 0;
    for (int tick = 0; tick < ticks; ++tick) {
        for (std::size_t i = 0; i < before.size(); ++i)
            before[i] = simulation.robots()[i].position;
        simulation.step();
        for (std::size_t i = 0; i < before.size(); ++i) {
            const Vec2& after = simulation.robots()[i].position;
            for (const auto& s : segments) {
                if (segments_cross(before[i], after, s)) {
                    ADD_FAILURE() << "robot " << i << " crossed a wall at tick " << tick;
                    return moves;
                }
            }
            if (!simulation.world().is_free(after, radius - 1e-6)) {
                ADD_FAILURE() << "robot " << i << " overlaps a wall at tick " << tick;
                return moves;
            }
            moves += (after - before[i]).squaredNorm() > 0.0;
        }
    }
    *wall_contacts = simulation.contacts().wall;
    return moves;
}

sim::Scenario fast_zigzag(int count, double speed) {
    sim::Scenario scenario = sim::load_scenario("zigzag");
    scenario.swarm.count = count;
    scenario.swarm.spawn = {0.5, 0.5, 39.5, 19.5};  // the whole lower room
    scenario.swarm.heading_deg.reset();             // random
    scenario.swarm.max_speed = scenario.swarm.min_speed = scenario.swarm.speed = speed;
    return scenario;
}

}  // namespace

TEST(WallCrossing, ThousandRobotsAtMaxSpeedTenThousandTicksInZigzag) {
    const auto max_speed = sim::load_scenario("zigzag").swarm.max_speed;
    std::uint64_t contacts = 0;
    EXPECT_GT(moves_without_crossing(fast_zigzag(1000, max_speed), 10000, &contacts), 5'000'000u);
    EXPECT_GT(contacts, 0u);  // they really met walls
}

TEST(WallCrossing, AbsurdSpeedStillNeverCrosses) {
    // 100 m/s: 3.3 m a tick, more than the corridor is wide. Solid robots that such jumps
    // squeeze together stay put for the tick (67,171 of 200,000 robot-ticks moved).
    std::uint64_t contacts = 0;
    EXPECT_GT(moves_without_crossing(fast_zigzag(200, 100.0), 1000, &contacts), 50'000u);
    EXPECT_GT(contacts, 0u);
}
