#include "sim/main_group.hpp"

#include <gtest/gtest.h>

#include <numbers>

TEST(MainGroup, IsTheLargestLinkedGroupWithItsCentroidHeadingAndRadius) {
    // A chain of three 1.5 m apart (linked at 2 m through the middle one), a pair far away.
    const std::vector<sim::Vec2> p = {{30, 30}, {0, 0}, {1.5, 0}, {3, 0}, {31, 30}};
    const std::vector<double> h = {0, 0, std::numbers::pi / 2, 0, 0};
    const auto g = sim::main_group(p, h, 2.0);
    EXPECT_EQ(g.members, (std::vector<std::uint32_t>{1, 2, 3}));
    EXPECT_TRUE(g.contains(2));
    EXPECT_FALSE(g.contains(0));
    EXPECT_NEAR(g.centroid.x(), 1.5, 1e-12);
    EXPECT_NEAR(g.centroid.y(), 0.0, 1e-12);
    EXPECT_NEAR(std::atan2(g.mean_direction.y(), g.mean_direction.x()), std::atan2(1.0, 2.0),
                1e-12);
    EXPECT_NEAR(g.radius_m, 1.5, 1e-12);
    // Linked at 1.5 m exactly they are not (closer than the link distance, strictly): the pair
    // {0, 4} and singletons; of equals the lowest robot index wins.
    EXPECT_EQ(sim::main_group(p, h, 1.5).members, (std::vector<std::uint32_t>{0, 4}));
}

TEST(MainGroup, OfEqualGroupsTheOneNearestTheGroupSteeredBeforeWins) {
    const std::vector<sim::Vec2> p = {{0, 0}, {1, 0}, {20, 0}, {21, 0}};
    const std::vector<double> h(4, 0.0);
    EXPECT_EQ(sim::main_group(p, h, 2.0).members, (std::vector<std::uint32_t>{0, 1}));
    EXPECT_EQ(sim::main_group(p, h, 2.0, sim::Vec2(19, 1)).members,
              (std::vector<std::uint32_t>{2, 3}));
    EXPECT_TRUE(sim::main_group({}, {}, 2.0).members.empty());
}
