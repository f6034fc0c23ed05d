// The fuzzy controller against hand computations.
#include "sim/fuzzy.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "sim/random.hpp"

using sim::FuzzyController;
using sim::FuzzyDef;
using sim::FuzzyTrace;
using sim::Triangle;

namespace {

// One input term covering everything, so the rule strengths are set by the other input.
FuzzyDef one_rule(Triangle output) {
    FuzzyDef def;
    def.distance = {{"any", {0, 0.5, 1}}};
    def.separation = {{"all", {0, 1, 1}}};
    def.integrity = {{"out", output}};
    def.rules = {{0, std::nullopt, 0}};
    return def;
}

}  // namespace

TEST(Fuzzy, TriangleMembershipWithShoulders) {
    const Triangle mid{0.2, 0.5, 0.6};
    EXPECT_DOUBLE_EQ(mid.membership(0.1), 0.0);
    EXPECT_DOUBLE_EQ(mid.membership(0.35), 0.5);
    EXPECT_DOUBLE_EQ(mid.membership(0.5), 1.0);
    EXPECT_NEAR(mid.membership(0.575), 0.25, 1e-12);
    EXPECT_DOUBLE_EQ(mid.membership(0.7), 0.0);
    const Triangle left{0, 0, 0.4};  // left shoulder
    EXPECT_DOUBLE_EQ(left.membership(0.0), 1.0);
    EXPECT_DOUBLE_EQ(left.membership(0.1), 0.75);
    const Triangle right{0.6, 1, 1};  // right shoulder
    EXPECT_DOUBLE_EQ(right.membership(1.0), 1.0);
    EXPECT_DOUBLE_EQ(right.membership(0.7), 0.25);
}

TEST(Fuzzy, SingleRuleFullStrengthGivesTheTriangleCentroid) {
    // A triangle's centroid is the mean of its vertices.
    const FuzzyController c(one_rule({0.2, 0.5, 0.9}));
    EXPECT_NEAR(c.integrity(0.5, 0.3), (0.2 + 0.5 + 0.9) / 3.0, 1e-12);
    const FuzzyController shoulder(one_rule({0, 0, 0.6}));
    EXPECT_NEAR(shoulder.integrity(0.5, 0.3), 0.2, 1e-12);
}

TEST(Fuzzy, SingleRuleClippedGivesTheTrapezoidCentroid) {
    // distance 0.25 in "any" [0, 0.5, 1]: strength 0.5; the output [0, 0.5, 1] clipped at 0.5 is
    // the symmetric trapezoid 0 - 0.25 - 0.75 - 1: centroid 0.5.
    const FuzzyController symmetric(one_rule({0, 0.5, 1}));
    FuzzyTrace trace;
    EXPECT_NEAR(symmetric.integrity(0.25, 0.0, &trace), 0.5, 1e-12);
    EXPECT_DOUBLE_EQ(trace.rule_strength.at(0), 0.5);
    // The right shoulder [0, 1, 1] clipped at 0.5: trapezoid with vertices (0,0) (0.5,0.5)
    // (1,0.5) (1,0): area 0.375, moment 1/24 + 0.1875 = 0.22916..., centroid 0.6111...
    const FuzzyController skewed(one_rule({0, 1, 1}));
    EXPECT_NEAR(skewed.integrity(0.25, 0.0), (1.0 / 24 + 0.1875) / 0.375, 1e-12);
}

TEST(Fuzzy, RulesAreAndedByMinAndAggregatedByMax) {
    FuzzyDef def;
    def.distance = {{"near", {0, 0, 1}}, {"far", {0, 1, 1}}};
    def.separation = {{"close", {0, 0, 1}}, {"far", {0, 1, 1}}};
    def.integrity = {{"low", {0, 0, 0.5}}, {"high", {0.5, 1, 1}}};
    def.rules = {{0, std::nullopt, 0},  // near -> low
                 {1, 0, 1},             // far and close -> high
                 {1, 1, 0}};            // far and far -> low
    const FuzzyController c(def);
    FuzzyTrace trace;
    const double y = c.integrity(0.8, 0.3, &trace);
    ASSERT_EQ(trace.rule_strength.size(), 3u);
    EXPECT_NEAR(trace.rule_strength[0], 0.2, 1e-12);  // near(0.8)
    EXPECT_NEAR(trace.rule_strength[1], 0.7, 1e-12);  // min(far 0.8, close 0.7)
    EXPECT_NEAR(trace.rule_strength[2], 0.3, 1e-12);  // min(far 0.8, far 0.3)
    EXPECT_NEAR(trace.term_strength[0], 0.3, 1e-12);  // max(0.2, 0.3)
    EXPECT_NEAR(trace.term_strength[1], 0.7, 1e-12);
    // Hand centroid: low [0,0,0.5] clipped at 0.3 is the trapezoid (0,0.3)-(0.35,0.3)-(0.5,0);
    // high [0.5,1,1] clipped at 0.7: (0.5,0)-(0.85,0.7)-(1,0.7). They do not overlap.
    const double low_area = 0.3 * 0.35 + 0.5 * 0.3 * 0.15;
    const double low_moment = 0.3 * 0.35 * 0.175 + 0.5 * 0.3 * 0.15 * (0.35 + 0.05);
    const double high_area = 0.5 * 0.7 * 0.35 + 0.7 * 0.15;
    const double high_moment = 0.5 * 0.7 * 0.35 * (0.5 + 2 * 0.35 / 3) + 0.7 * 0.15 * 0.925;
    EXPECT_NEAR(y, (low_moment + high_moment) / (low_area + high_area), 1e-12);
}

TEST(Fuzzy, OverlappingTermsAreAggregatedByTheirUpperEnvelope) {
    // Two equal triangles at the same place: the max is the triangle itself.
    FuzzyDef def = one_rule({0.2, 0.4, 0.8});
    def.integrity.push_back({"twin", {0.2, 0.4, 0.8}});
    def.rules.push_back({0, std::nullopt, 1});
    EXPECT_NEAR(FuzzyController(def).integrity(0.5, 0.5), (0.2 + 0.4 + 0.8) / 3.0, 1e-12);
}

TEST(Fuzzy, InputsAreClampedAndMuScales) {
    FuzzyDef def = sim::default_fuzzy();
    def.mu_max = 2.5;
    const FuzzyController c(def);
    EXPECT_DOUBLE_EQ(c.integrity(-3, 0.2), c.integrity(0, 0.2));
    EXPECT_DOUBLE_EQ(c.integrity(0.7, 9), c.integrity(0.7, 1));
    EXPECT_DOUBLE_EQ(c.mu(0.9, 0.2), 2.5 * c.integrity(0.9, 0.2));
}

TEST(Fuzzy, DefaultsSuppressNearObstaclesAndWhenCutOff) {
    const FuzzyController c(sim::default_fuzzy());
    const double free_in_swarm = c.mu(1.0, 0.2);
    EXPECT_GT(free_in_swarm, 0.8);
    EXPECT_LT(c.mu(0.05, 0.2), 0.2);  // an obstacle very near
    EXPECT_LT(c.mu(1.0, 1.0), 0.2);   // nobody within ZOA
    EXPECT_LT(c.mu(0.4, 0.5), free_in_swarm);
}

TEST(Fuzzy, ValidationFindsGapsAndBadTerms) {
    EXPECT_EQ(sim::validate_fuzzy(sim::default_fuzzy()), "");
    FuzzyDef gap = sim::default_fuzzy();
    gap.rules = {{0, std::nullopt, 0}};  // only "near": nothing fires far from obstacles
    EXPECT_NE(sim::validate_fuzzy(gap).find("fuzzy.rules: no rule fires at distance"),
              std::string::npos);
    FuzzyDef point_gap = one_rule({0, 0.5, 1});
    point_gap.distance = {{"low", {0, 0, 0.5}}, {"high", {0.5, 1, 1}}};  // both 0 at 0.5
    point_gap.rules = {{0, std::nullopt, 0}, {1, std::nullopt, 0}};
    EXPECT_NE(sim::validate_fuzzy(point_gap).find("no rule fires at distance 0.5"),
              std::string::npos);
    FuzzyDef bad = sim::default_fuzzy();
    bad.integrity[1].shape = {0.6, 0.5, 0.8};
    EXPECT_EQ(sim::validate_fuzzy(bad),
              "fuzzy.integrity.medium: must be [a, b, c] with a <= b <= c and a < c");
    bad = sim::default_fuzzy();
    bad.distance[0].shape = {-0.1, 0, 0.3};
    EXPECT_EQ(sim::validate_fuzzy(bad), "fuzzy.distance.near: feet must lie in [0, 1]");
}

// The controller's every bit matters: mu enters eq. 10, so a change in the last bit changes every
// recording's state hashes. This hash of the shipped rule base's output over a lattice that hits
// each breakpoint and 200,000 random inputs (some outside [0, 1]) was taken before the
// controller was made faster; any rewrite must keep it.
TEST(FuzzyController, ShippedRuleBaseGivesTheSameBitsAsBefore) {
    const FuzzyController controller(sim::default_fuzzy());
    std::uint64_t hash = 0xcbf29ce484222325ULL;
    const auto add = [&](double v) {
        unsigned char bytes[sizeof v];
        std::memcpy(bytes, &v, sizeof v);
        for (unsigned char b : bytes)
            hash = (hash ^ b) * 0x100000001b3ULL;
    };
    for (int i = 0; i <= 400; ++i) {
        for (int j = 0; j <= 400; ++j)
            add(controller.integrity(i / 400.0, j / 400.0));
    }
    for (std::uint32_t k = 0; k < 200000; ++k) {
        const double d = sim::random_uniform({3, k, 0, sim::RandomPurpose::spawn_x}) * 1.2 - 0.1;
        const double s = sim::random_uniform({3, k, 0, sim::RandomPurpose::spawn_y}) * 1.2 - 0.1;
        add(controller.integrity(d, s));
    }
    EXPECT_EQ(hash, 0x8a4480722a71f94eu);
}
