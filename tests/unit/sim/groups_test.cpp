// Groups of the swarm (shared control): swarm.groups read strictly, each group spawned in its own
// box, and a command addressed to one group obeyed by its robots alone, while robots far from
// them evolve bit for bit as without the command.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "sim/scenario.hpp"
#include "sim/script_pilot.hpp"
#include "sim/simulation.hpp"

namespace {

using nlohmann::json;

// Two groups of 6 in the two far corners of a 60 m square (over 40 m apart, far beyond r_ZOA),
// each heading away from the other.
json two_groups() {
    return json::parse(R"({
      "name": "two_groups", "world": {"bounds": [0, 0, 60, 60]},
      "swarm": {"count": 12, "heading_deg": 0,
                "groups": [{"name": "a", "count": 6, "spawn": {"box": [2, 2, 8, 8]}, "heading_deg": 225},
                           {"name": "b", "count": 6, "spawn": {"box": [52, 52, 58, 58]}, "heading_deg": 45}]},
      "sim": {"seed": 3}
    })");
}

std::string error_of(const json& doc) {
    try {
        sim::parse_scenario(doc.dump(), "g.json");
    } catch (const sim::ScenarioError& e) {
        return e.what();
    }
    return "no error";
}

}  // namespace

TEST(Groups, AreReadWithTheirSpawnsAndEveryMistakeIsNamed) {
    const auto s = sim::parse_scenario(two_groups().dump());
    ASSERT_EQ(s.swarm.groups.size(), 2u);
    EXPECT_EQ(sim::group_count(s.swarm), 2);
    EXPECT_EQ(sim::group_name(s.swarm, 1), "b");
    EXPECT_EQ(sim::group_index(s.swarm, "a"), 0);
    EXPECT_EQ(sim::group_index(s.swarm, "all"), -1);
    EXPECT_EQ(s.swarm.groups[1].heading_deg, 45);
    EXPECT_EQ(s.swarm.spawn.x0, 2) << "the swarm's spawn is the groups' bounding box";
    EXPECT_EQ(s.swarm.spawn.x1, 58);

    const auto plain = sim::load_shipped_scenario("open_field");
    EXPECT_EQ(sim::group_count(plain.swarm), 1);
    EXPECT_EQ(sim::group_name(plain.swarm, 0), "all");
    EXPECT_EQ(sim::group_index(plain.swarm, "all"), 0);

    struct Case {
        std::function<void(json&)> spoil;
        std::string message;
    };
    const std::vector<Case> cases = {
        {[](json& d) { d["swarm"]["groups"][1]["count"] = 5; },
         "g.json: swarm.groups: the groups' counts add up to 11, not swarm.count (12)"},
        {[](json& d) { d["swarm"]["groups"][1]["name"] = "a"; },
         "g.json: swarm.groups[1].name: names another group too: \"a\""},
        {[](json& d) { d["swarm"]["groups"][0]["name"] = "Room A"; },
         "g.json: swarm.groups[0].name: must be 1-32 of a-z, 0-9, '_' and '-', got \"Room A\""},
        {[](json& d) { d["swarm"]["groups"][0]["name"] = std::string(33, 'a'); },
         "g.json: swarm.groups[0].name: must be 1-32"},
        {[](json& d) {
             d["swarm"]["groups"][0]["spawn"] = {{"box", {2, 2, 80, 8}}};
         },
         "g.json: swarm.groups[0].spawn.box: must lie inside world.bounds"},
        {[](json& d) {
             d["swarm"]["groups"][0]["spawn"] = {{"points", {{1, 1}}}};
         },
         "g.json: swarm.groups[0].spawn.points: must have one point a robot (6), got 1"},
        {[](json& d) { d["swarm"]["groups"][0]["colour"] = "red"; },
         "g.json: swarm.groups[0].colour"},
        {[](json& d) {
             d["swarm"]["spawn"] = {{"box", {1, 1, 5, 5}}};
         },
         "g.json: swarm.spawn: must not be given with swarm.groups"},
        {[](json& d) { d["swarm"]["groups"] = json::array(); },
         "g.json: swarm.groups: must hold 1 to 32 groups"},
        {[](json& d) { d["swarm"]["groups"][0]["count"] = 0; }, "g.json: swarm.groups[0].count"},
    };
    for (const auto& c : cases) {
        json doc = two_groups();
        c.spoil(doc);
        EXPECT_EQ(error_of(doc).substr(0, c.message.size()), c.message);
    }
}

TEST(Groups, EachGroupSpawnsInItsOwnBoxWithItsHeading) {
    const sim::Simulation simulation(sim::parse_scenario(two_groups().dump()));
    const auto robots = simulation.robots();
    for (std::size_t i = 0; i < robots.size(); ++i) {
        const bool in_a = i < 6;
        EXPECT_EQ(robots[i].group, in_a ? 0 : 1) << "robots are numbered group by group";
        const sim::Box box = in_a ? sim::Box{2, 2, 8, 8} : sim::Box{52, 52, 58, 58};
        EXPECT_TRUE(box.contains(robots[i].position)) << i;
        EXPECT_NEAR(robots[i].heading, sim::wrap_angle(sim::deg_to_rad(in_a ? 225 : 45)), 1e-12);
    }
}

TEST(Groups, ACommandToOneGroupTurnsItAloneAndLeavesTheOtherBitForBit) {
    const auto scenario = sim::parse_scenario(two_groups().dump());
    sim::Simulation commanded(scenario), alone(scenario);
    const sim::AddressedCommand turn_a{{0, 0, 20}, 0};
    for (int t = 0; t < 90; ++t) {
        commanded.step(t == 30 ? std::span(&turn_a, 1) : std::span<const sim::AddressedCommand>{});
        alone.step();
        if (t == 30) {
            for (std::size_t i = 0; i < 12; ++i)
                EXPECT_EQ(commanded.decisions()[i].commanded, i < 6) << i;
        }
    }
    bool a_differs = false;
    for (std::size_t i = 0; i < 12; ++i) {
        const auto& c = commanded.robots()[i];
        const auto& u = alone.robots()[i];
        if (i >= 6) {
            EXPECT_EQ(c.heading, u.heading) << i;
            EXPECT_EQ(c.position.x(), u.position.x()) << i;
            EXPECT_EQ(c.position.y(), u.position.y()) << i;
        } else {
            a_differs |= c.heading != u.heading;
        }
    }
    EXPECT_TRUE(a_differs) << "group a turned";
    EXPECT_NE(commanded.state_hash(), alone.state_hash());
}

TEST(Groups, ACommandToEveryGroupIsTheOneCommandOfASwarmWithoutGroups) {
    auto scenario = sim::load_shipped_scenario("two_obstacles");
    sim::Simulation addressed(scenario), plain(scenario);
    const sim::AddressedCommand both[] = {{{0.02, 0, 10}, std::nullopt}};
    for (int t = 0; t < 60; ++t) {
        addressed.step(t % 7 == 0 ? std::span(both) : std::span<const sim::AddressedCommand>{});
        plain.step(t % 7 == 0 ? both[0].command : sim::ManualCommand{});
    }
    EXPECT_EQ(addressed.state_hash(), plain.state_hash());
}

TEST(Groups, OverARadioOnlyTheAddressedGroupGetsPackets) {
    json doc = two_groups();
    doc["control"] = {{"link", {{"base", {30, 30}}, {"uplink", {{"latency_ms", 100}}}}}};
    sim::Simulation simulation(sim::parse_scenario(doc.dump()));
    const sim::AddressedCommand turn_b{{0, 0, 15}, 1};
    simulation.step(std::span(&turn_b, 1));
    const auto& in_flight = simulation.state().link.in_flight;
    ASSERT_FALSE(in_flight.empty());
    for (const auto& p : in_flight)
        EXPECT_GE(p.robot, 6u) << "a packet for a robot of group a";
}

TEST(Groups, AScriptLineMayNameAGroup) {
    const auto scenario = sim::parse_scenario(two_groups().dump());
    sim::ScriptPilot pilot(R"({"tick": 3, "d_angle_deg": 5, "group": "b"}
{"tick": 3, "d_angle_deg": 2}
{"tick": 3, "d_angle_deg": 1, "group": "b"})",
                           scenario.swarm);
    sim::SwarmView view;
    view.tick = 3;
    const auto commands = pilot.commands(view);
    ASSERT_EQ(commands.size(), 2u);
    EXPECT_FALSE(commands[0].group);
    EXPECT_EQ(commands[0].command.d_angle_deg, 2);
    EXPECT_EQ(commands[1].group, 1);
    EXPECT_EQ(commands[1].command.d_angle_deg, 6) << "merged with the other line for b";
    try {
        sim::ScriptPilot bad(R"({"tick": 1, "d_angle_deg": 5, "group": "c"})", scenario.swarm);
        FAIL() << "an unknown group was taken";
    } catch (const std::invalid_argument& e) {
        EXPECT_STREQ(e.what(), "line 1: group: names no group of the scenario (a, b), got \"c\"");
    }
}
