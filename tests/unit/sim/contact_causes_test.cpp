#include "sim/contact_causes.hpp"

#include <gtest/gtest.h>

#include "test_scenarios.hpp"

namespace {

sim::RobotDecision decided(sim::SteeringRule rule, bool commanded = false) {
    sim::RobotDecision d;
    d.rule = rule;
    d.commanded = commanded;
    return d;
}

}  // namespace

TEST(ContactCause, TheFirstThatHoldsOfObstacleCommandAlignmentRepulsion) {
    using R = sim::SteeringRule;
    using C = sim::ContactCause;
    EXPECT_EQ(sim::contact_cause(decided(R::obstacle), decided(R::repulsion, true)), C::obstacle);
    EXPECT_EQ(sim::contact_cause(decided(R::repulsion), decided(R::repulsion, true)), C::command);
    EXPECT_EQ(sim::contact_cause(decided(R::repulsion), decided(R::orientation)),
              C::orientation_attraction);
    EXPECT_EQ(sim::contact_cause(decided(R::attraction), decided(R::none)),
              C::orientation_attraction);
    EXPECT_EQ(sim::contact_cause(decided(R::repulsion), decided(R::repulsion)), C::repulsion);
    EXPECT_EQ(sim::contact_cause(decided(R::none), decided(R::none)), C::none);
    EXPECT_STREQ(sim::rule_name(R::orientation_attraction), "orientation/attraction");
    EXPECT_STREQ(sim::contact_cause_name(C::command), "command");
}

TEST(ContactLog, RecordsEveryContactThatBeganOnlyWhenAsked) {
    // A crowded square: robots touch within a few seconds.
    const auto scenario = test_scenarios::open_square(60, 6.0, 3);
    sim::SimulationOptions explain;
    explain.explain_contacts = true;
    sim::Simulation explained(scenario, explain), plain(scenario);
    sim::ContactLog log;
    for (int t = 0; t < 300; ++t) {
        explained.step();
        plain.step();
        EXPECT_TRUE(plain.contacts_begun().empty());
        log.observe(explained);
    }
    ASSERT_GT(explained.contacts().robot, 10u);
    EXPECT_EQ(log.records().size(), explained.contacts().robot);
    EXPECT_EQ(plain.state_hash(), explained.state_hash()) << "explaining changed the run";
    std::uint64_t by_cause = 0;
    for (std::uint64_t n : log.by_cause())
        by_cause += n;
    EXPECT_EQ(by_cause, log.records().size());
    for (const auto& r : log.records()) {
        EXPECT_LT(r.robots.a, r.robots.b);
        EXPECT_GT(r.tick, 0u);
    }
}
