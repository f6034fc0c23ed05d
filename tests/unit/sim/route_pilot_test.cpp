#include "sim/route_pilot.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace {

sim::Scenario open_room_with_route() {
    return sim::parse_scenario(R"({"name": "room", "world": {"bounds": [0, 0, 100, 100]},
      "swarm": {"count": 7, "spawn": {"box": [1, 1, 99, 99]}, "min_speed": 0.1,
                "zones": {"zor": 1, "zoo": 2, "zoa": 6}, "zone_scale": [0.4, 2]},
      "route": [[50, 50, 1.0], [50, 90, 1.0], [50, 95, 1.0]]})");
}

// Four robots at (50, 60) heading east, three 50 m away near (10, 10) heading north.
sim::SwarmView split_swarm(std::uint64_t tick) {
    sim::SwarmView view;
    view.tick = view.picture_tick = tick;
    view.positions = {{49.5, 59.5}, {50.5, 59.5}, {49.5, 60.5}, {50.5, 60.5},
                      {10, 10},     {10.5, 10},   {10, 10.5}};
    view.headings = {0, 0, 0, 0, std::numbers::pi / 2, std::numbers::pi / 2, std::numbers::pi / 2};
    return view;
}

}  // namespace

TEST(RoutePilot, SteersTheMainGroupAtTheConsolesRateAndSteps) {
    sim::RoutePilot pilot(open_room_with_route());
    int commands = 0;
    for (std::uint64_t tick = 0; tick < 30; ++tick) {
        const auto c = pilot.command(split_swarm(tick));
        if (!c)
            continue;
        ++commands;
        // The main group heads east, the route north of it: turn left by at most a key's 3
        // degrees; speed and zones within the console's 3 % a command.
        EXPECT_GT(c->d_angle_deg, 0.0);
        EXPECT_LE(c->d_angle_deg, 3.0);
        EXPECT_LE(std::abs(c->d_speed), 0.03);
        EXPECT_LE(std::abs(c->d_zones), 0.03);
        EXPECT_EQ(sim::validate_command(*c), "");
    }
    EXPECT_EQ(commands, 15);
    const sim::PilotStep& step = pilot.steps().back();
    EXPECT_EQ(step.group_size, 4u);
    EXPECT_NEAR(step.group_centroid.x(), 50, 1e-12);
    EXPECT_NEAR(step.group_centroid.y(), 60, 1e-12);
    EXPECT_EQ(pilot.waypoint(), 1u) << "the group cut the corner past the first waypoint";
    EXPECT_EQ(pilot.mode(), sim::PilotMode::travel);
}

TEST(RoutePilot, GoesBackForRobotsLeftBehindThenGivesUpOnThem) {
    sim::RoutePilot::Params params;
    params.left_behind_s = 3;
    params.give_up_s = 10;
    sim::RoutePilot pilot(open_room_with_route(), params);
    std::uint64_t tick = 0;
    for (; tick <= 100; ++tick)  // 3.3 s
        pilot.command(split_swarm(tick));
    EXPECT_EQ(pilot.mode(), sim::PilotMode::fetch);
    const sim::PilotStep& fetching = pilot.steps().back();
    EXPECT_EQ(fetching.left_behind, 3u);
    EXPECT_EQ(fetching.aim, sim::Vec2(10, 10.5)) << "aimed at the nearest robot left behind";
    EXPECT_GT(fetching.command.d_zones, 0.0) << "wider zones reach it from farther";
    EXPECT_TRUE(pilot.lost().empty());
    for (; tick <= 100 + 10 * 30 + 2; ++tick)
        pilot.command(split_swarm(tick));
    EXPECT_EQ(pilot.lost(), (std::vector<std::uint32_t>{4, 5, 6}));
    EXPECT_EQ(pilot.mode(), sim::PilotMode::travel);
}
