#pragma once
// Scenarios for the sim tests, built from JSON text like a user's file.
#include <string>

#include "sim/scenario.hpp"

namespace test_scenarios {

// An open square world with `count` robots, zones 1/2/4 m.
inline sim::Scenario open_square(int count, double side = 30.0, std::uint64_t seed = 1,
                                 const std::string& extra_swarm = "") {
    const std::string s = std::to_string(side);
    return sim::parse_scenario(
        R"({"name": "test", "world": {"bounds": [0, 0, )" + s + ", " + s +
        R"(]}, "swarm": {"count": )" + std::to_string(count) + R"(, "spawn": {"box": [1, 1, )" +
        std::to_string(side - 1) + ", " + std::to_string(side - 1) +
        R"(]}, "heading_deg": "random", "zones": {"zor": 1, "zoo": 2, "zoa": 4})" + extra_swarm +
        R"(}, "sim": {"seed": )" + std::to_string(seed) + "}}");
}

}  // namespace test_scenarios
