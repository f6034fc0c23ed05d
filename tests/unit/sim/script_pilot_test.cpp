#include "sim/script_pilot.hpp"

#include <gtest/gtest.h>

TEST(ScriptPilot, CommandsActAtTheirTickAndMerge) {
    sim::ScriptPilot pilot(R"({"tick": 3, "d_angle_deg": 5}
{"tick": 3, "d_angle_deg": -2, "d_speed": 0.1}

{"tick": 10, "d_zones": -0.05})");
    EXPECT_EQ(pilot.size(), 2u);
    sim::SwarmView view;
    view.tick = 2;
    EXPECT_FALSE(pilot.command(view));
    view.tick = 3;
    const auto c = pilot.command(view);
    ASSERT_TRUE(c);
    EXPECT_DOUBLE_EQ(c->d_angle_deg, 3);
    EXPECT_NEAR(c->d_speed, 0.1, 1e-15);
    view.tick = 10;
    EXPECT_DOUBLE_EQ(pilot.command(view)->d_zones, -0.05);
}

TEST(ScriptPilot, MalformedLinesNameTheLineAndField) {
    auto error = [](const std::string& text) {
        try {
            sim::ScriptPilot pilot(text);
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string("(accepted)");
    };
    EXPECT_EQ(error("{\"tick\": 1}\nnot json"), "line 2: must be a JSON object");
    EXPECT_EQ(error(R"({"d_angle_deg": 1})"), "line 1: tick: must be a whole number >= 0");
    EXPECT_EQ(error(R"({"tick": -4})"), "line 1: tick: must be a whole number >= 0");
    EXPECT_EQ(error(R"({"tick": 1, "d_angel_deg": 1})"), "line 1: d_angel_deg: unknown key");
    EXPECT_EQ(error(R"({"tick": 1, "d_speed": "up"})"), "line 1: d_speed: must be a number");
    EXPECT_EQ(error(R"({"tick": 1, "d_angle_deg": 90})"),
              "line 1: d_angle_deg: must be within [-45, 45], got 90");
}
