#include "sim/geometry.hpp"

#include <gtest/gtest.h>

#include <numbers>

TEST(Geometry, WrapAngleStaysInHalfOpenRange) {
    constexpr double pi = std::numbers::pi;
    EXPECT_DOUBLE_EQ(sim::wrap_angle(0.5), 0.5);
    EXPECT_DOUBLE_EQ(sim::wrap_angle(pi), pi);
    EXPECT_DOUBLE_EQ(sim::wrap_angle(-pi), pi);
    EXPECT_NEAR(sim::wrap_angle(3 * pi / 2), -pi / 2, 1e-15);
    EXPECT_NEAR(sim::wrap_angle(-5 * pi / 2), -pi / 2, 1e-15);
}

TEST(Geometry, SignedAngle) {
    EXPECT_NEAR(sim::signed_angle({1, 0}, {0, 1}), std::numbers::pi / 2, 1e-15);
    EXPECT_NEAR(sim::signed_angle({1, 0}, {0, -3}), -std::numbers::pi / 2, 1e-15);
    EXPECT_EQ(sim::signed_angle({1, 0}, {0, 0}), 0.0);
}

TEST(Geometry, ClosestPointAndPolylineDistance) {
    const sim::Segment s{{0, 0}, {10, 0}};
    EXPECT_EQ(sim::closest_point_on_segment(s, {3, 4}), sim::Vec2(3, 0));
    EXPECT_EQ(sim::closest_point_on_segment(s, {-3, 4}), sim::Vec2(0, 0));
    EXPECT_DOUBLE_EQ(sim::distance_to_polyline({{0, 0}, {10, 0}, {10, 10}}, {12, 5}), 2.0);
    EXPECT_DOUBLE_EQ(sim::distance_to_polyline({{1, 1}}, {4, 5}), 5.0);
}
