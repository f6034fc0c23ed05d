// Keyframes of a swarm with groups: each robot's group kept (version 3), a swarm without groups
// as before (version 1), and a group the scenario does not have refused on restore.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "db/keyframe.hpp"
#include "sim/simulation.hpp"

namespace {

using nlohmann::json;

// Three groups of two robots at given points: robots 2-5 outside the first group.
sim::Scenario three_groups() {
    json groups = json::array();
    for (int g = 0; g < 3; ++g) {
        const double x = 5 + 20 * g;
        groups.push_back({{"name", "g" + std::to_string(g)},
                          {"count", 2},
                          {"spawn", {{"points", {{x, 5}, {x, 7}}}}}});
    }
    const json doc = {{"name", "three"},
                      {"world", {{"bounds", {0, 0, 60, 20}}}},
                      {"swarm", {{"count", 6}, {"groups", groups}}},
                      {"sim", {{"seed", 4}}}};
    return sim::parse_scenario(doc.dump());
}

}  // namespace

TEST(KeyframeGroups, AKeyframeKeepsEachRobotsGroup) {
    sim::Simulation simulation(three_groups());
    simulation.step();
    const auto bytes = db::encode_keyframe(simulation.state());
    EXPECT_EQ(bytes[0], 3) << "version 3: groups, no link";
    const auto decoded = db::decode_keyframe(bytes, 6);
    ASSERT_TRUE(decoded);
    EXPECT_FALSE(db::decode_keyframe(bytes.substr(0, bytes.size() - 1), 6)) << "cut short";
    sim::Simulation resumed(three_groups());
    ASSERT_TRUE(resumed.restore(*decoded));
    EXPECT_EQ(resumed.state_hash(), simulation.state_hash());
    EXPECT_EQ(resumed.robots()[5].group, 2);

    const sim::Simulation plain(sim::load_shipped_scenario("open_field"));
    EXPECT_EQ(db::encode_keyframe(plain.state())[0], 1) << "without groups, as before";
    auto foreign = *decoded;
    foreign.robots[0].group = 3;
    EXPECT_FALSE(resumed.restore(foreign)) << "a group the scenario does not have";
}
