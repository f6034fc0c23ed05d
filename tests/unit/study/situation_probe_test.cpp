// Situation-awareness probes: the truth a frozen state gives (robots cut off, the swarm's centre)
// and the scoring of a participant's answers against it, with each bad answer named.
#include "study/situation_probe.hpp"

#include <gtest/gtest.h>

using namespace server;

namespace {

// Three robots close together, one 1 m off them (linked, zoa 4 m), and two far away: a group
// of four, two cut off.
sim::Scenario arena() {
    sim::Scenario s = sim::load_shipped_scenario("open_field");
    s.swarm.zones.zoa = 4;
    return s;
}

std::vector<sim::RobotState> robots_at(const std::vector<sim::Vec2>& where) {
    std::vector<sim::RobotState> robots(where.size());
    for (std::size_t k = 0; k < where.size(); ++k)
        robots[k].position = where[k];
    return robots;
}

std::string refusal(const SituationProbe& probe, const ProbeTruth& truth,
                    const ProbeAnswer& answer) {
    try {
        score_probe(0, probe, truth, answer);
    } catch (const StudyError& e) {
        return e.what();
    }
    return "accepted";
}

}  // namespace

TEST(SituationProbe, TheTruthIsTheRobotsOutsideTheLargestGroupAndTheMeanPosition) {
    const auto robots = robots_at({{10, 10}, {11, 10}, {10, 11}, {13.5, 10}, {30, 30}, {2, 38}});
    const ProbeTruth truth = probe_truth(robots, arena(), 120);
    EXPECT_EQ(truth.tick, 120u);
    EXPECT_EQ(truth.robots, 6);
    EXPECT_EQ(truth.cut_off, 2) << "(13.5, 10) is within 4 m of (10, 10)'s group";
    EXPECT_DOUBLE_EQ(truth.centre.x(), (10 + 11 + 10 + 13.5 + 30 + 2) / 6.0);
    EXPECT_DOUBLE_EQ(truth.centre.y(), (10 + 10 + 11 + 10 + 30 + 38) / 6.0);

    const auto together = robots_at({{10, 10}, {11, 10}, {12, 10}});
    EXPECT_EQ(probe_truth(together, arena(), 0).cut_off, 0);
}

TEST(SituationProbe, AnswersAreScoredAgainstTheTruthItemByItem) {
    const auto robots = robots_at({{10, 10}, {11, 10}, {10, 11}, {13.5, 10}, {30, 30}, {2, 38}});
    const ProbeTruth truth = probe_truth(robots, arena(), 120);
    const SituationProbe both;
    const auto items = score_probe(1, both, truth, {5, sim::Vec2(16, 19)});
    EXPECT_EQ(probe_questionnaire(1), "sa_probe_2");
    EXPECT_EQ(items.at("tick"), 120);
    EXPECT_EQ(items.at("cut_off"), 5);
    EXPECT_EQ(items.at("cut_off_truth"), 2);
    EXPECT_EQ(items.at("cut_off_error"), 3);
    EXPECT_EQ(items.at("centre_x"), 16);
    EXPECT_DOUBLE_EQ(items.at("centre_truth_y"), truth.centre.y());
    EXPECT_DOUBLE_EQ(items.at("centre_error_m"), (sim::Vec2(16, 19) - truth.centre).norm());

    SituationProbe centre_only;
    centre_only.cut_off = false;
    const auto centre = score_probe(0, centre_only, truth, {std::nullopt, sim::Vec2(1, 1)});
    EXPECT_FALSE(centre.contains("cut_off"));
    EXPECT_EQ(asked_by(centre_only), std::vector<std::string>{"centre"});
    EXPECT_EQ(asked_by(both), (std::vector<std::string>{"cut_off", "centre"}));
    EXPECT_TRUE(centre.contains("centre_error_m"));
}

TEST(SituationProbe, AMissingOrImpossibleAnswerIsNamed) {
    const ProbeTruth truth = probe_truth(robots_at({{10, 10}, {30, 30}}), arena(), 9);
    const SituationProbe both;
    EXPECT_EQ(refusal(both, truth, {std::nullopt, sim::Vec2(1, 1)}),
              "sa_probe_1.cut_off: must be answered");
    EXPECT_EQ(refusal(both, truth, {1, std::nullopt}),
              "sa_probe_1.centre: must be answered (a point in the arena)");
    EXPECT_EQ(refusal(both, truth, {1.5, sim::Vec2(1, 1)}),
              "sa_probe_1.cut_off: must be a whole number of robots from 0 to 2");
    EXPECT_EQ(refusal(both, truth, {3, sim::Vec2(1, 1)}),
              "sa_probe_1.cut_off: must be a whole number of robots from 0 to 2");
    EXPECT_EQ(refusal(both, truth, {-1, sim::Vec2(1, 1)}),
              "sa_probe_1.cut_off: must be a whole number of robots from 0 to 2");
    EXPECT_EQ(refusal(both, truth, {1, sim::Vec2(-5, 1)}),
              "sa_probe_1.centre: must be a point in the arena");
    EXPECT_EQ(refusal(both, truth, {1, sim::Vec2(std::nan(""), 1)}),
              "sa_probe_1.centre: must be a point in the arena");
    EXPECT_EQ(refusal(both, truth, {1, sim::Vec2(1, 1)}), "accepted");
}
