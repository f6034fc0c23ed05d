// A participant's plan: training first, then each block in the participant's Williams row,
// repeated; an override may reorder a block's trials and nothing else.
#include "study/trial_plan.hpp"

#include <gtest/gtest.h>

#include <set>

#include "study/trial_order.hpp"

using namespace server;

namespace {

const std::string kStudies = std::string(SWARM_SOURCE_DIR) + "/studies/";

std::vector<std::string> names(const StudyProtocol& p, const std::vector<PlannedTrial>& plan) {
    std::vector<std::string> out;
    for (const auto& t : plan)
        out.push_back(p.conditions[static_cast<std::size_t>(t.condition)].name);
    return out;
}

}  // namespace

TEST(TrialPlan, Fig6IsTrainingThenTheFourLinkConditionsInEachParticipantsWilliamsRow) {
    const auto fig6 = load_study(kStudies + "fig6_links_down.json");
    std::set<std::vector<std::string>> rows;
    for (int ordinal = 0; ordinal < 4; ++ordinal) {
        const auto plan = trial_plan(fig6, ordinal);
        ASSERT_EQ(plan.size(), 5u);
        EXPECT_TRUE(plan[0].training);
        EXPECT_EQ(plan[0].block, "training");
        const auto flown = names(fig6, plan);
        EXPECT_EQ(flown[0], "training");
        rows.insert({flown.begin() + 1, flown.end()});
        // The block follows participant_order() for this ordinal, mapped to its conditions.
        const auto order = participant_order(4, ordinal, fig6.seed);
        for (std::size_t k = 0; k < 4; ++k)
            EXPECT_EQ(plan[k + 1].condition, fig6.blocks[0].conditions[order[k]]) << ordinal;
    }
    EXPECT_EQ(rows.size(), 4u) << "four participants, the four rows of the square";
    EXPECT_EQ(names(fig6, parse_plan(fig6, plan_json(fig6, trial_plan(fig6, 2)))),
              names(fig6, trial_plan(fig6, 2)));
}

TEST(TrialPlan, AnOverrideMayReorderABlockButNotDropMoveOrAddATrial) {
    const auto fig6 = load_study(kStudies + "fig6_links_down.json");
    const auto plan = trial_plan(fig6, 0);
    auto entry = [](const std::string& c, const std::string& block, bool training) {
        return std::string(R"({"condition":")") + c + R"(","block":")" + block +
               R"(","repetition":1,"training":)" + (training ? "true" : "false") + "}";
    };
    const std::string t = entry("training", "training", true);
    auto main = [&](const std::string& c) { return entry(c, "main", false); };
    const std::string reordered = "[" + t + "," + main("links_9") + "," + main("links_8") + "," +
                                  main("links_5") + "," + main("links_0") + "]";
    EXPECT_EQ(names(fig6, parse_plan(fig6, reordered, &plan)),
              (std::vector<std::string>{"training", "links_9", "links_8", "links_5", "links_0"}));
    const std::vector<std::string> refused = {
        "[" + main("links_9") + "," + t + "," + main("links_8") + "," + main("links_5") + "," +
            main("links_0") + "]",  // moved
        "[" + t + "," + main("links_9") + "," + main("links_8") + "," + main("links_5") +
            "]",  // dropped
        "[" + t + "," + main("links_9") + "," + main("links_9") + "," + main("links_5") + "," +
            main("links_0") + "]",  // one twice, one missing
    };
    for (const auto& text : refused)
        EXPECT_THROW(parse_plan(fig6, text, &plan), StudyError) << text;
    try {
        parse_plan(fig6, "[" + main("links_7") + "]");
        FAIL();
    } catch (const StudyError& e) {
        EXPECT_STREQ(e.what(), "plan[0].condition: no condition 'links_7' in the protocol");
    }
}
