#include "sim/scenario.hpp"

#include "sim/simulation.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace {

const char* kValid = R"({
  "name": "ok",
  "world": {"bounds": [0, 0, 40, 40], "walls": [[1, 1, 5, 1]],
            "obstacles": [{"box": [20, 20, 4, 4]}, {"polygon": [[30, 30], [34, 30], [32, 34]]}]},
  "swarm": {"count": 10, "spawn": {"box": [2, 2, 10, 10]}, "heading_deg": 90,
            "speed": 0.5, "min_speed": 0.0, "max_speed": 2.0, "robot_radius": 0.15,
            "zones": {"zor": 0.6, "zoo": 1.5, "zoa": 4.0}, "zone_scale": [0.25, 4.0],
            "turn_rate_deg_s": 120, "fov_deg": 360, "noise_rad": 0.0},
  "control": {"lost_channels": ["angle"], "failed_links": [3, 7]},
  "sim": {"dt": 0.0333333, "seed": 1},
  "route": [[6, 6, 1.0], [20, 35, 2.0]],
  "goal": {"box": [15, 30, 25, 38]}
})";

// The valid scenario with one JSON pointer replaced (or removed when `value` is null).
std::string with(const std::string& pointer, const nlohmann::json& value, bool remove = false) {
    auto j = nlohmann::json::parse(kValid);
    const nlohmann::json::json_pointer p(pointer);
    if (remove) {
        j[p.parent_pointer()].erase(p.back());
    } else {
        j[p] = value;
    }
    return j.dump();
}

std::string error_of(const std::string& text) {
    try {
        sim::parse_scenario(text, "bad.json");
    } catch (const sim::ScenarioError& e) {
        return e.what();
    }
    return "(accepted)";
}

}  // namespace

TEST(Scenario, TheFullFormatLoads) {
    const auto s = sim::parse_scenario(kValid);
    EXPECT_EQ(s.name, "ok");
    EXPECT_EQ(s.world.walls.size(), 1u);
    ASSERT_EQ(s.world.obstacles.size(), 2u);
    EXPECT_EQ(s.world.obstacles[0].points.size(), 4u);
    EXPECT_EQ(s.world.obstacles[0].points[0], sim::Vec2(18, 18));
    EXPECT_EQ(s.swarm.count, 10);
    EXPECT_EQ(*s.swarm.heading_deg, 90);
    EXPECT_EQ(s.swarm.zones.zoa, 4.0);
    EXPECT_EQ(s.control.failed_links, (std::vector<int>{3, 7}));
    EXPECT_FALSE(s.control.lost_speed);
    EXPECT_EQ(s.route.size(), 2u);
    EXPECT_EQ(s.route[1].zone_scale, 2.0);
    ASSERT_TRUE(s.goal);
    EXPECT_EQ(s.goal->y1, 38);
    EXPECT_EQ(s.source_json, kValid);
}

TEST(Scenario, RandomHeadingAndDefaults) {
    const auto s = sim::parse_scenario(with("/swarm/heading_deg", "random"));
    EXPECT_FALSE(s.swarm.heading_deg);
    const auto minimal = sim::parse_scenario(
        R"({"name": "m", "world": {"bounds": [0, 0, 5, 5]}, "swarm": {"count": 1, "spawn": {"box": [1, 1, 2, 2]}}})");
    EXPECT_DOUBLE_EQ(minimal.dt, 1.0 / 30.0);
    EXPECT_EQ(minimal.seed, 1u);
    EXPECT_FALSE(minimal.goal);
}

struct BadCase {
    std::string text;
    std::string message;
};

TEST(Scenario, MalformedFilesNameTheKeyAndTheProblem) {
    const std::vector<BadCase> cases = {
        {"{not json", "bad.json: not valid JSON"},
        {"[1, 2]", "bad.json: : must be an object"},
        {with("/name", nullptr, true), "bad.json: name: is required"},
        {with("/wrold", 1), "bad.json: wrold: unknown key"},
        {with("/swarm/zones/zoa", 1.0), "bad.json: swarm.zones.zoa: must be >= zoo (1.5), got 1"},
        {with("/swarm/zones/zoo", 0.5), "bad.json: swarm.zones.zoo: must be >= zor (0.6), got 0.5"},
        {with("/swarm/zones/zro", 0.5), "bad.json: swarm.zones.zro: unknown key"},
        {with("/swarm/count", 0), "bad.json: swarm.count: must be in [1, 1e+06], got 0"},
        {with("/swarm/count", 2.5), "bad.json: swarm.count: must be a whole number"},
        {with("/swarm/speed", "fast"), "bad.json: swarm.speed: must be a number"},
        {with("/swarm/speed", 3.0),
         "bad.json: swarm.speed: must be within [min_speed, max_speed], got 3"},
        {with("/swarm/spawn/box", {2, 2, 50, 10}),
         "bad.json: swarm.spawn.box: must lie inside world.bounds"},
        {with("/world/bounds", {0, 0, -1, 40}),
         "bad.json: world.bounds: must be [x0, y0, x1, y1] with x1 > x0 and y1 > y0"},
        {with("/world/bounds", {0, 0, 40}),
         "bad.json: world.bounds: must be an array of 4 numbers"},
        {with("/world/walls/0", {1, 1, 1, 1}),
         "bad.json: world.walls[0]: a wall needs two distinct end points"},
        {with("/world/obstacles/0", {{"box", {1, 1, 1, 1}}, {"polygon", {{1, 1}, {2, 2}, {1, 2}}}}),
         "bad.json: world.obstacles[0]: must have exactly one of \"box\" or \"polygon\""},
        {with("/world/obstacles/1/polygon", {{1, 1}, {2, 2}}),
         "bad.json: world.obstacles[1].polygon: needs at least 3 points"},
        {with("/swarm/zone_scale", {1.5, 4}),
         "bad.json: swarm.zone_scale: must be [min, max] with 0 < min <= 1 <= max <= 100"},
        {with("/swarm/fov_deg", 400), "bad.json: swarm.fov_deg: must be in [0.001, 360], got 400"},
        {with("/control/failed_links", {3, 10}),
         "bad.json: control.failed_links[1]: robot 10 does not exist (swarm.count is 10)"},
        {with("/control/failed_links", {3, 3}), "bad.json: control.failed_links[1]: listed twice"},
        {with("/control/lost_channels", {"speed"}),
         "bad.json: control.lost_channels: must include \"angle\" (a failed link never steers)"},
        {with("/control/lost_channels", {"angle", "heading"}),
         "bad.json: control.lost_channels[1]: must be \"angle\", \"speed\" or \"zones\""},
        {with("/sim/dt", 0), "bad.json: sim.dt: must be in [0.0001, 1], got 0"},
        {with("/route/1", {20, 35, 9.0}),
         "bad.json: route[1][2]: zone scale must be within swarm.zone_scale"},
        {with("/route/0", {60, 6, 1.0}), "bad.json: route[0]: must lie inside world.bounds"},
        {with("/goal/box", {15, 30, 25, 48}), "bad.json: goal.box: must lie inside world.bounds"},
        {with("/route/1", {{"at", {20, 35}}, {"speed", 3.0}}),
         "bad.json: route[1].speed: must be in [0, 2], got 3"},
        {with("/route/1", {{"at", {20, 35}}, {"passage", "yes"}}),
         "bad.json: route[1].passage: must be true or false"},
        {with("/route/1", {{"at", {20, 35}}, {"pasage", true}}),
         "bad.json: route[1].pasage: unknown key"},
        {with("/route/1", {{"zone_scale", 1.0}}), "bad.json: route[1].at: is required"},
        {with("/route/1", {{"at", {20, 35}}, {"zone_scale", 9.0}}),
         "bad.json: route[1].zone_scale: zone scale must be within swarm.zone_scale"},
        {with("/route/0", {{"at", {6, 6}}, {"passage", true}}),
         "bad.json: route[0].passage: the first waypoint has no way to it"},
        {with("/route/1", "here"),
         "bad.json: route[1]: must be [x, y, zone_scale] or {\"at\": [x, y], ...}"},
        {with("/swarm/spawn", {{"points", {{2, 2}, {3, 3}}}}),
         "bad.json: swarm.spawn.points: must have one point a robot (10), got 2"},
        {with("/swarm/spawn", {{"box", {2, 2, 10, 10}}, {"points", {{2, 2}}}}),
         "bad.json: swarm.spawn: must have exactly one of \"box\" or \"points\""},
        {with("/world/walls/0/2", "x"), "bad.json: world.walls[0][2]: must be a finite number"},
        {with("/goal/time_limit_s", 0),
         "bad.json: goal.time_limit_s: must be in [0.001, 86400], got 0"},
        {with("/swarm/combine", "mean"),
         "bad.json: swarm.combine: must be \"paper\", \"couzin\" (= \"couzin_sums\") or "
         "\"couzin_unit_terms\""},
    };
    for (const auto& c : cases) {
        EXPECT_EQ(error_of(c.text).substr(0, c.message.size()), c.message) << c.text;
    }
    EXPECT_GE(cases.size(), 10u);
}

TEST(Scenario, ShippedScenariosLoadByName) {
    for (const char* name : {"open_field", "zigzag", "two_obstacles"}) {
        const auto s = sim::load_scenario(name);
        EXPECT_EQ(s.name, name);
        EXPECT_FALSE(s.route.empty()) << name;
        EXPECT_TRUE(s.goal) << name;
    }
    EXPECT_EQ(sim::load_scenario("zigzag.json").name, "zigzag");
}

TEST(Scenario, MissingFileIsAClearError) {
    try {
        sim::load_scenario("no_such_scenario");
        FAIL();
    } catch (const sim::ScenarioError& e) {
        EXPECT_NE(std::string(e.what()).find("no_such_scenario: no such scenario file"),
                  std::string::npos);
    }
}

TEST(Scenario, AWaypointMaySetASpeedAndMarkAPassage) {
    const auto s = sim::parse_scenario(
        with("/route", {{6, 6, 1.0},
                        {{"at", {20, 35}}, {"zone_scale", 0.5}, {"speed", 0.3}, {"passage", true}},
                        {{"at", {30, 35}}}}));
    ASSERT_EQ(s.route.size(), 3u);
    EXPECT_FALSE(s.route[0].speed);
    EXPECT_FALSE(s.route[0].passage);
    EXPECT_EQ(s.route[1].position, sim::Vec2(20, 35));
    EXPECT_EQ(s.route[1].zone_scale, 0.5);
    EXPECT_EQ(*s.route[1].speed, 0.3);
    EXPECT_TRUE(s.route[1].passage);
    EXPECT_EQ(s.route[2].zone_scale, 1.0);  // the default
    EXPECT_FALSE(s.route[2].passage);
}

TEST(Scenario, RobotsMayStartAtGivenPoints) {
    nlohmann::json points = nlohmann::json::array();
    for (int k = 0; k < 10; ++k)
        points.push_back({2.0 + k, 3.0});
    const auto s = sim::parse_scenario(with("/swarm/spawn", {{"points", points}}));
    ASSERT_EQ(s.swarm.spawn_points.size(), 10u);
    const sim::Simulation simulation(s);
    EXPECT_EQ(simulation.robots()[4].position, sim::Vec2(6, 3));
    points[5] = {6.1, 3.0};  // touching robot 4
    try {
        sim::Simulation overlapping(
            sim::parse_scenario(with("/swarm/spawn", {{"points", points}})));
        ADD_FAILURE() << "two robots on one spot accepted";
    } catch (const sim::ScenarioError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "swarm.spawn.points[5]: robot 5 would touch a wall or another robot there");
    }
}
