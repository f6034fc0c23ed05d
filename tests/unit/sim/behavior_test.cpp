// Eq. 1-5 of the paper against values computed by hand.
#include "sim/behavior.hpp"

#include <gtest/gtest.h>

#include <cmath>

using sim::Vec2;

namespace {

const Vec2 kEast(1, 0);
const sim::ZoneRadii kRadii{1.0, 2.0, 3.0};

void expect_vec(const Vec2& actual, const Vec2& expected) {
    EXPECT_NEAR(actual.x(), expected.x(), 1e-12);
    EXPECT_NEAR(actual.y(), expected.y(), 1e-12);
}

}  // namespace

TEST(Behavior, ZonesAreClassifiedByDistance) {
    sim::ZoneSums sums(kEast, kRadii, -1.0);
    sums.add({0.99, 0}, kEast);  // ZOR: d < zor
    sums.add({1.0, 0}, kEast);   // ZOO: zor <= d < zoo
    sums.add({0, 2.0}, kEast);   // ZOA: zoo <= d < zoa
    sums.add({3.0, 0}, kEast);   // outside: d >= zoa
    sums.add({0, 0}, kEast);     // on top of the robot: not perceived
    EXPECT_EQ(sums.count_r(), 1);
    EXPECT_EQ(sums.count_o(), 1);
    EXPECT_EQ(sums.count_a(), 1);
}

TEST(Behavior, Eq1RepulsionIsTheNegatedMeanUnitOffset) {
    sim::ZoneSums sums(kEast, kRadii, -1.0);
    sums.add({0.5, 0}, kEast);
    sums.add({0, -0.5}, kEast);
    // -((1, 0) + (0, -1)) / 2
    expect_vec(sums.repulsion(), {-0.5, 0.5});
}

TEST(Behavior, Eq2AttractionIsTheMeanUnitOffset) {
    sim::ZoneSums sums(kEast, kRadii, -1.0);
    sums.add({2.5, 0}, kEast);
    sums.add({0, -2.5}, kEast);
    sums.add({-2.0, 2.0}, kEast);  // d = 2.83: unit (-0.7071, 0.7071)
    const double h = std::sqrt(0.5);
    expect_vec(sums.attraction(), {(1.0 - h) / 3.0, (-1.0 + h) / 3.0});
}

TEST(Behavior, Eq3OrientationIsTheMeanNeighbourDirection) {
    sim::ZoneSums sums(kEast, kRadii, -1.0);
    sums.add({1.5, 0}, {0, 1});
    sums.add({0, 1.5}, {1, 0});
    expect_vec(sums.orientation(), {0.5, 0.5});
}

TEST(Behavior, EmptyZonesFallBackToTheOwnDirection) {
    const Vec2 dir(0.6, 0.8);
    sim::ZoneSums sums(dir, kRadii, -1.0);
    expect_vec(sums.repulsion(), dir);
    expect_vec(sums.orientation(), dir);
    expect_vec(sums.attraction(), dir);
}

TEST(Behavior, BlindAngleBehindHidesNeighbours) {
    // fov 270 degrees: blind when the offset is more than 135 degrees from the direction.
    sim::ZoneSums sums(kEast, kRadii, std::cos(sim::deg_to_rad(135)));
    sums.add({-0.5, 0}, kEast);    // straight behind: 180 degrees, blind
    sums.add({-0.5, 0.6}, kEast);  // 129.8 degrees: seen
    EXPECT_EQ(sums.count_r(), 1);
}

TEST(Behavior, SeparationIsTheMeanOfTheFourNearestMissingOnesCountedAsZoa) {
    sim::ZoneSums sums(kEast, kRadii, -1.0);
    sums.add({0.5, 0}, kEast);
    sums.add({0, 1.5}, kEast);
    EXPECT_NEAR(sums.separation(), (0.5 + 1.5 + 3.0 + 3.0) / 4.0, 1e-12);
    sums.add({0, -0.7}, kEast);
    sums.add({2.0, 0}, kEast);
    sums.add({0, 2.5}, kEast);  // fifth: not among the 4 nearest
    EXPECT_NEAR(sums.separation(), (0.5 + 0.7 + 1.5 + 2.0) / 4.0, 1e-12);
}

TEST(Behavior, Eq4ObstacleHasTheHighestPriority) {
    sim::ZoneSums sums(kEast, kRadii, -1.0);
    sums.add({0.5, 0}, kEast);
    const auto c = sim::combine_directions(sums, kEast, Vec2(0, -1));
    EXPECT_EQ(c.rule, sim::SteeringRule::obstacle);
    expect_vec(c.v_c, {0, -1});
}

TEST(Behavior, Eq4RepulsionInhibitsOrientationAndAttraction) {
    sim::ZoneSums sums(kEast, kRadii, -1.0);
    sums.add({0.5, 0}, kEast);
    sums.add({1.5, 0}, {0, 1});
    sums.add({2.5, 0}, kEast);
    const auto c = sim::combine_directions(sums, kEast, std::nullopt);
    EXPECT_EQ(c.rule, sim::SteeringRule::repulsion);
    expect_vec(c.v_c, {-1, 0});
}

TEST(Behavior, Eq4OrientationAloneAttractionAloneAndTheirAverage) {
    sim::ZoneSums only_o(kEast, kRadii, -1.0);
    only_o.add({1.5, 0}, {0, 1});
    auto c = sim::combine_directions(only_o, kEast, std::nullopt);
    EXPECT_EQ(c.rule, sim::SteeringRule::orientation);
    expect_vec(c.v_c, {0, 1});

    sim::ZoneSums only_a(kEast, kRadii, -1.0);
    only_a.add({0, 2.5}, kEast);
    c = sim::combine_directions(only_a, kEast, std::nullopt);
    EXPECT_EQ(c.rule, sim::SteeringRule::attraction);
    expect_vec(c.v_c, {0, 1});

    sim::ZoneSums both(kEast, kRadii, -1.0);
    both.add({1.5, 0}, {0, 1});  // v_O = (0, 1)
    both.add({0, -2.5}, kEast);  // unit (0, -1) and
    both.add({2.5, 0}, kEast);   // unit (1, 0): v_A = (0.5, -0.5)
    c = sim::combine_directions(both, kEast, std::nullopt);
    EXPECT_EQ(c.rule, sim::SteeringRule::orientation_attraction);
    expect_vec(c.v_c, {0.25, 0.25});

    sim::ZoneSums nobody(kEast, kRadii, -1.0);
    c = sim::combine_directions(nobody, kEast, std::nullopt);
    EXPECT_EQ(c.rule, sim::SteeringRule::none);
    expect_vec(c.v_c, kEast);
}

TEST(Behavior, Eq5SteeringAngleIsSignedAndClampedToTheTurningRate) {
    const double theta = sim::deg_to_rad(4.0);
    EXPECT_NEAR(sim::steering_angle(kEast, {1, 0.01}, theta), std::atan(0.01), 1e-15);
    EXPECT_NEAR(sim::steering_angle(kEast, {1, -0.01}, theta), -std::atan(0.01), 1e-15);
    EXPECT_DOUBLE_EQ(sim::steering_angle(kEast, {0, 1}, theta), theta);
    EXPECT_DOUBLE_EQ(sim::steering_angle(kEast, {0, -1}, theta), -theta);
    EXPECT_DOUBLE_EQ(sim::steering_angle(kEast, {-1, 1e-9}, theta), theta);
    EXPECT_DOUBLE_EQ(sim::steering_angle(kEast, {0, 0}, theta), 0.0);
    // Exactly at the limit: unchanged.
    const Vec2 at_limit(std::cos(theta), std::sin(theta));
    EXPECT_NEAR(sim::steering_angle(kEast, at_limit, theta), theta, 1e-15);
}

TEST(Behavior, Eq5NoiseIsAddedBeforeTheLimit) {
    const double theta = sim::deg_to_rad(4.0);
    EXPECT_NEAR(sim::steering_angle(kEast, kEast, theta, 0.01), 0.01, 1e-15);
    EXPECT_DOUBLE_EQ(sim::steering_angle(kEast, kEast, theta, 1.0), theta);
}

TEST(Behavior, Eq10FinalAngleWeighsTheCommandByMu) {
    EXPECT_DOUBLE_EQ(sim::final_angle(0.1, 0.0, 0.5), 0.1);               // swarm only
    EXPECT_DOUBLE_EQ(sim::final_angle(0.1, 1.0, 0.5), 0.3);               // (0.1 + 0.5) / 2
    EXPECT_DOUBLE_EQ(sim::final_angle(0.1, 3.0, -0.5), (0.1 - 1.5) / 4);  // (0.1 + 3 * -0.5) / 4
    // The formula alone; the simulation applies it only on a tick with an angle command.
    EXPECT_DOUBLE_EQ(sim::final_angle(0.2, 1.0, 0.0), 0.1);
}

TEST(Behavior, CouzinReadingsCombineUnitTermsOrUnnormalisedSums) {
    sim::ZoneSums sums(kEast, kRadii, -1.0);
    sums.add({1.5, 0}, {0, 1});   // v_O = (0, 1)
    sums.add({1.6, 0}, {0, -1});  // v_O = (0, 0): cancelled headings ...
    sums.add({0, 1.4}, {1, 0});   // ... plus (1, 0): v_O = (1/3, 0)
    sums.add({0, 2.5}, kEast);    // v_A = (0, 1)
    const auto paper = sim::combine_directions(sums, kEast, std::nullopt);
    const auto unit_terms =
        sim::combine_directions(sums, kEast, std::nullopt, sim::Combination::couzin_unit_terms);
    const auto printed =
        sim::combine_directions(sums, kEast, std::nullopt, sim::Combination::couzin_sums);
    expect_vec(paper.v_c, {1.0 / 6.0, 0.5});
    expect_vec(unit_terms.v_c, {0.5, 0.5});
    // d_o = (0, 1) + (0, -1) + (1, 0) + the robot's own (1, 0); d_a = (0, 1); 1/2 (d_o + d_a).
    expect_vec(printed.v_c, {1.0, 0.5});
}

TEST(Behavior, CouzinsPrintedFormSeesRepulsionBehindIt) {
    const double cos_half_fov = std::cos(sim::deg_to_rad(270.0) / 2.0);
    const sim::Vec2 behind(-0.5, 0.0);  // inside the ZOR, straight behind: in the blind angle
    sim::ZoneSums blind(kEast, kRadii, cos_half_fov, true);
    sim::ZoneSums sees(kEast, kRadii, cos_half_fov, false);
    blind.add(behind, kEast);
    sees.add(behind, kEast);
    EXPECT_EQ(blind.count_r(), 0);
    EXPECT_EQ(sees.count_r(), 1);
    sees.add({-2.0, 0.0}, kEast);  // behind in the ZOA: still blind
    EXPECT_EQ(sees.count_a(), 0);
    EXPECT_FALSE(sim::blind_in_zor(sim::Combination::couzin_sums));
    EXPECT_TRUE(sim::blind_in_zor(sim::Combination::couzin_unit_terms));
}
