// Our exact Mamdani controller against fuzzylite (centroid at resolution 10,000) on the shipped
// rule base and on each shipped scenario's: 10,000 random input pairs must agree within 1e-5.
#include <gtest/gtest.h>

#include "fuzzylite_engine.hpp"
#include "sim/random.hpp"
#include "sim/scenario.hpp"

namespace {

void expect_agreement(const sim::FuzzyDef& def, std::uint64_t seed) {
    const sim::FuzzyController ours(def);
    testing_support::FuzzyliteController reference(def, 10000);
    double worst = 0.0;
    for (std::uint32_t k = 0; k < 10000; ++k) {
        const double d = sim::random_uniform({seed, k, 0, sim::RandomPurpose::spawn_x});
        const double s = sim::random_uniform({seed, k, 0, sim::RandomPurpose::spawn_y});
        const double a = ours.integrity(d, s), b = reference.integrity(d, s);
        worst = std::max(worst, std::abs(a - b));
        ASSERT_NEAR(a, b, 1e-5) << "distance " << d << " separation " << s;
    }
    ::testing::Test::RecordProperty("worst_difference", std::to_string(worst));
}

}  // namespace

TEST(FuzzyliteReference, DefaultRuleBaseAgrees) {
    expect_agreement(sim::default_fuzzy(), 11);
}

TEST(FuzzyliteReference, ShippedScenariosAgree) {
    for (const char* name : {"open_field", "zigzag", "two_obstacles"}) {
        SCOPED_TRACE(name);
        expect_agreement(sim::load_scenario(name).fuzzy, 12);
    }
}

TEST(FuzzyliteReference, AnOddRuleBaseWithInteriorShouldersAgrees) {
    sim::FuzzyDef def;
    def.distance = {{"a", {0, 0, 0.7}}, {"b", {0.3, 0.3, 1}}, {"e", {0.8, 1, 1}}};
    def.separation = {{"c", {0, 0, 0.6}}, {"d", {0.1, 1, 1}}};
    def.integrity = {{"x", {0, 0.3, 0.3}}, {"y", {0.1, 0.5, 0.9}}, {"z", {0.7, 0.7, 1}}};
    def.rules = {{0, 0, 0}, {0, 1, 1}, {1, std::nullopt, 2}, {std::nullopt, 1, 1}, {2, 0, 1}};
    ASSERT_EQ(sim::validate_fuzzy(def), "");
    expect_agreement(def, 13);
}
