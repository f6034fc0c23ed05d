// `swarmpilot study validate` through the executable: a shipped study is summarised, a broken one
// is refused with its problem named.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "server_process.hpp"

using namespace testing_support;

namespace {

const std::string kStudies = std::string(SWARM_SOURCE_DIR) + "/studies/";

}  // namespace

TEST(StudyCli, ValidateSummarisesEachShippedStudy) {
    const auto fig6 = run_swarmpilot("study validate " + kStudies + "fig6_links_down.json");
    EXPECT_EQ(fig6.exit_code, 0) << fig6.output;
    for (const std::string expected :
         {"study fig6_links_down",
          "condition links_9: two_obstacles, seed 1001, 10 robots, 9 links down",
          "training: training", "block main: links_0, links_5, links_8, links_9 x1, Williams order",
          "5 trials a participant", "participant 4, block main: "})
        EXPECT_NE(fig6.output.find(expected), std::string::npos) << expected << "\n" << fig6.output;
    const auto radio = run_swarmpilot("study validate " + kStudies + "radio_latency.json");
    EXPECT_EQ(radio.exit_code, 0) << radio.output;
    EXPECT_NE(radio.output.find("between ghost: ghost_off ghost_on"), std::string::npos)
        << radio.output;
    EXPECT_NE(radio.output.find("condition latency_500: two_obstacles, seed 2001, 10 robots, 0 "
                                "links down, radio uplink 500 ms, downlink 0 ms"),
              std::string::npos)
        << radio.output;
}

TEST(StudyCli, ValidateNamesTheFirstProblemAndExits1) {
    auto doc = nlohmann::json::parse(read_file(kStudies + "fig6_links_down.json"));
    doc["conditions"]["links_5"]["fail_links"] = 50;
    const std::string path = fresh_temp_dir("study") + "/broken.json";
    std::ofstream(path) << doc.dump();
    const auto broken = run_swarmpilot("study validate " + path);
    EXPECT_EQ(broken.exit_code, 1) << broken.output;
    EXPECT_NE(broken.output.find(path + ": conditions.links_5.fail_links: is more than the 10 "
                                        "robots of the scenario"),
              std::string::npos)
        << broken.output;
    const auto missing = run_swarmpilot("study validate /nonexistent/study.json");
    EXPECT_EQ(missing.exit_code, 1);
    EXPECT_NE(missing.output.find("cannot be read"), std::string::npos) << missing.output;
    EXPECT_NE(run_swarmpilot("study").exit_code, 0) << "a subcommand is required";
}
