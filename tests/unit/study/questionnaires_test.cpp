// Answers to a study's questionnaires: checked item by item and scored (raw TLX, SUS).
#include "study/questionnaires.hpp"

#include <gtest/gtest.h>

using namespace server;

namespace {

const std::string kStudies = std::string(SWARM_SOURCE_DIR) + "/studies/";

std::string refusal(const std::string& name, const StudyProtocol& p,
                    const std::map<std::string, std::string>& answers) {
    try {
        score_answers(name, p, answers);
    } catch (const StudyError& e) {
        return e.what();
    }
    return "accepted";
}

std::map<std::string, std::string> sus_answers(const std::vector<int>& values) {
    std::map<std::string, std::string> a;
    for (std::size_t k = 0; k < values.size(); ++k)
        a["q" + std::to_string(k + 1)] = std::to_string(values[k]);
    return a;
}

}  // namespace

TEST(Questionnaires, RawTlxIsTheMeanOfItsSixSubscalesInStepsOfFive) {
    const StudyProtocol none;
    std::map<std::string, std::string> tlx = {{"mental", "70"},   {"physical", "10"},
                                              {"temporal", "55"}, {"performance", "25"},
                                              {"effort", "60"},   {"frustration", "40"}};
    const auto scored = score_answers("nasa_tlx", none, tlx);
    ASSERT_TRUE(scored.score);
    EXPECT_DOUBLE_EQ(*scored.score, (70 + 10 + 55 + 25 + 60 + 40) / 6.0);
    EXPECT_EQ(scored.items.at("temporal"), 55);
    tlx["mental"] = "72";
    EXPECT_EQ(refusal("nasa_tlx", none, tlx), "nasa_tlx.mental: must be in steps of 5");
    tlx["mental"] = "105";
    EXPECT_NE(refusal("nasa_tlx", none, tlx).find("nasa_tlx.mental: must be a number from 0"),
              std::string::npos);
    tlx.erase("mental");
    EXPECT_EQ(refusal("nasa_tlx", none, tlx), "nasa_tlx.mental: must be answered");
    tlx["mental"] = "50";
    tlx["mood"] = "5";
    EXPECT_EQ(refusal("nasa_tlx", none, tlx),
              "nasa_tlx.mood: is not an item of this questionnaire");
}

TEST(Questionnaires, SusScoresOddItemsUpAndEvenItemsDownToZeroToHundred) {
    const StudyProtocol none;
    EXPECT_DOUBLE_EQ(*score_answers("sus", none, sus_answers({5, 1, 5, 1, 5, 1, 5, 1, 5, 1})).score,
                     100);
    EXPECT_DOUBLE_EQ(*score_answers("sus", none, sus_answers({1, 5, 1, 5, 1, 5, 1, 5, 1, 5})).score,
                     0);
    EXPECT_DOUBLE_EQ(*score_answers("sus", none, sus_answers({3, 3, 3, 3, 3, 3, 3, 3, 3, 3})).score,
                     50);
    EXPECT_DOUBLE_EQ(*score_answers("sus", none, sus_answers({4, 2, 4, 2, 4, 2, 4, 2, 4, 2})).score,
                     75);
    EXPECT_EQ(refusal("sus", none, sus_answers({4, 2, 4, 2, 4, 2, 4, 2, 4, 6})).substr(0, 26),
              "sus.q10: must be a number ");
    EXPECT_EQ(refusal("sus", none, sus_answers({4, 2, 4})), "sus.q4: must be answered");
    EXPECT_THROW(questionnaire_items("tlx", none), StudyError);
}

TEST(Questionnaires, AFormOfTheProtocolChecksItsItemsAndHasNoScore) {
    const auto radio = load_study(kStudies + "radio_latency.json");
    const auto scored = score_answers(
        "delay", radio, {{"noticed_delay", "6"}, {"strategy", "I waited for the swarm"}});
    EXPECT_FALSE(scored.score);
    EXPECT_EQ(scored.items.at("noticed_delay"), 6);
    EXPECT_EQ(scored.items.at("strategy"), 1) << "a choice is kept as its index";
    EXPECT_EQ(score_answers("delay", radio, {{"noticed_delay", "2"}}).items.size(), 1u)
        << "an optional item may be left out";
    EXPECT_EQ(refusal("delay", radio, {{"noticed_delay", "2.5"}}),
              "delay.noticed_delay: must be a whole point of the scale");
    EXPECT_NE(refusal("delay", radio, {{"noticed_delay", "8"}}).find("must be a number from 1"),
              std::string::npos);
    EXPECT_EQ(refusal("delay", radio, {{"noticed_delay", "3"}, {"strategy", "luck"}}),
              "delay.strategy: must be one of the item's choices, not 'luck'");
    EXPECT_EQ(questionnaire_items("delay", radio).size(), 2u);
}

TEST(Questionnaires, DemographicsAreTheProtocolsOwnItemsCheckedAsAForm) {
    const auto fig6 = load_study(kStudies + "fig6_links_down.json");
    const auto scored =
        score_answers("demographics", fig6, {{"age", "31"}, {"games", "every week"}});
    EXPECT_EQ(scored.items.at("age"), 31);
    EXPECT_EQ(scored.items.at("games"), 2) << "a choice is kept as its index";
    EXPECT_FALSE(scored.score);
    EXPECT_TRUE(score_answers("demographics", fig6, {}).items.empty()) << "both are optional";
    EXPECT_EQ(refusal("demographics", fig6, {{"age", "200"}}).rfind("demographics.age: ", 0), 0u);
    EXPECT_EQ(refusal("demographics", fig6, {{"name", "Ana"}}),
              "demographics.name: is not an item of this questionnaire");
    const StudyProtocol none;
    EXPECT_EQ(refusal("demographics", none, {{"age", "31"}}),
              "demographics.age: is not an item of this questionnaire")
        << "a protocol without demographic items asks for none";
}
