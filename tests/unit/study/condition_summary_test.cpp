// The report's intervals against values worked by hand (Student's t table, Wilson's formula).
#include "study/condition_summary.hpp"

#include <gtest/gtest.h>

using namespace server;

TEST(ConditionSummary, StudentsTAndWilsonsIntervalsAreTheTextbooks) {
    const auto t = t_interval({1, 2, 3, 4, 5});  // sd 1.5811, t(4) = 2.776
    EXPECT_EQ(t.n, 5);
    EXPECT_DOUBLE_EQ(t.mean, 3);
    EXPECT_NEAR(t.low, 1.0368, 1e-3);
    EXPECT_NEAR(t.high, 4.9632, 1e-3);
    const auto one = t_interval({7});
    EXPECT_EQ(one.low, 7);
    EXPECT_EQ(one.high, 7);
    const auto w = wilson_interval(8, 10);
    EXPECT_DOUBLE_EQ(w.mean, 0.8);
    EXPECT_NEAR(w.low, 0.4902, 1e-3);
    EXPECT_NEAR(w.high, 0.9433, 1e-3);
    const auto all = wilson_interval(5, 5);
    EXPECT_LT(all.low, 1);
    EXPECT_DOUBLE_EQ(all.high, 1);
    EXPECT_EQ(wilson_interval(0, 0).n, 0);
}

TEST(ConditionSummary, OnlyTrialsDoneOutsideTrainingCountAndTimeIsOverSuccesses) {
    StudyProtocol protocol;
    protocol.conditions.resize(2);
    protocol.conditions[0].name = "a";
    protocol.conditions[1].name = "b";
    auto trial = [](const std::string& condition, const std::string& state, bool training,
                    double success, double time) {
        TrialData d;
        d.condition = condition;
        d.trial.state = state;
        d.training = training;
        d.measures = {{"success", success}, {"robot_contacts", 2}, {"wall_contacts", 1}};
        if (success == 1)
            d.measures["completion_time_s"] = time;
        d.tlx = 40;
        return d;
    };
    const std::vector<TrialData> data = {
        trial("a", "done", false, 1, 20), trial("a", "done", false, 0, 0),
        trial("a", "aborted", false, 1, 5), trial("a", "done", true, 1, 5),
        trial("a", "done", false, 1, 30)};
    const auto rows = summarise(protocol, data);
    ASSERT_EQ(rows.size(), 1u) << "b has no trial";
    EXPECT_EQ(rows[0].success.n, 3);
    EXPECT_NEAR(rows[0].success.mean, 2.0 / 3, 1e-12);
    EXPECT_EQ(rows[0].completion_time.n, 2);
    EXPECT_DOUBLE_EQ(rows[0].completion_time.mean, 25);
    EXPECT_DOUBLE_EQ(rows[0].contacts.mean, 3);
    EXPECT_EQ(rows[0].tlx.n, 3);
}
