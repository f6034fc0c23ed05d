// Groups through the command line: `swarmpilot run` with a script that turns group a alone. Group
// b, spawned far from a, moves bit for bit as in a run without the command (trajectories.csv
// prints every number in its shortest exact form); group a does not; a script line naming a
// group the scenario lacks is refused before anything is written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "server_process.hpp"

using testing_support::fresh_temp_dir;
using testing_support::read_file;
using testing_support::run_swarmpilot;

namespace {

const char* kTwoGroups = R"({
  "name": "two_groups", "world": {"bounds": [0, 0, 60, 60]},
  "swarm": {"count": 12,
            "groups": [{"name": "a", "count": 6, "spawn": {"box": [2, 2, 8, 8]}, "heading_deg": 225},
                       {"name": "b", "count": 6, "spawn": {"box": [52, 52, 58, 58]}, "heading_deg": 45}]},
  "sim": {"seed": 3}
})";

// The rows of trajectories.csv whose last cell (the group) is `group`, without that cell.
std::vector<std::string> rows_of(const std::string& csv, const std::string& group) {
    std::vector<std::string> rows;
    std::istringstream lines(csv);
    for (std::string line; std::getline(lines, line);) {
        if (line.size() > group.size() && line.ends_with("," + group))
            rows.push_back(line.substr(0, line.size() - group.size() - 1));
    }
    return rows;
}

}  // namespace

TEST(GroupsRun, AScriptTurningGroupALeavesGroupBAsARunWithoutTheCommand) {
    const std::string dir = fresh_temp_dir("groups-run");
    std::ofstream(dir + "/two.json") << kTwoGroups;
    std::ofstream(dir + "/turn_a.jsonl") << R"({"tick": 30, "d_angle_deg": 20, "group": "a"})"
                                         << "\n";
    const std::string common = "run --scenario " + dir + "/two.json --ticks 120 --out ";
    const auto turned =
        run_swarmpilot(common + dir + "/turned --pilot script:" + dir + "/turn_a.jsonl");
    ASSERT_EQ(turned.exit_code, 0) << turned.output;
    const auto plain = run_swarmpilot(common + dir + "/plain");
    ASSERT_EQ(plain.exit_code, 0) << plain.output;

    const std::string with = read_file(dir + "/turned/trajectories.csv");
    const std::string without = read_file(dir + "/plain/trajectories.csv");
    EXPECT_TRUE(with.starts_with("tick,robot,x,y,heading,speed,mu,link,group\n"));
    const auto b_with = rows_of(with, "b"), b_without = rows_of(without, "b");
    ASSERT_EQ(b_with.size(), 6u * 121u) << "every robot of b at every tick";
    EXPECT_EQ(b_with, b_without) << "group b is not group a's";
    EXPECT_NE(rows_of(with, "a"), rows_of(without, "a")) << "group a turned";

    std::ofstream(dir + "/unknown.jsonl") << R"({"tick": 30, "d_angle_deg": 20, "group": "c"})"
                                          << "\n";
    const auto refused =
        run_swarmpilot(common + dir + "/refused --pilot script:" + dir + "/unknown.jsonl");
    EXPECT_NE(refused.exit_code, 0);
    EXPECT_NE(refused.output.find("line 1: group: names no group of the scenario (a, b)"),
              std::string::npos)
        << refused.output;
    EXPECT_FALSE(std::filesystem::exists(dir + "/refused")) << "nothing written";
}
