#include "sim/world.hpp"

#include <gtest/gtest.h>

#include "sim/random.hpp"

using sim::Vec2;

namespace {

sim::World box_world() {
    sim::WorldDef def;
    def.bounds = {0, 0, 20, 20};
    def.walls = {{{10, 0}, {10, 15}}};  // a wall across most of the room
    def.obstacles = {{{{14, 14}, {16, 14}, {16, 16}, {14, 16}}}};
    return sim::World(def, 2.0);
}

}  // namespace

TEST(World, NearestWallPointWithinRadius) {
    const auto world = box_world();
    const auto q = world.nearest_wall_point({9, 5}, 1.5);
    ASSERT_TRUE(q);
    EXPECT_EQ(*q, Vec2(10, 5));
    EXPECT_FALSE(world.nearest_wall_point({5, 5}, 1.5));
    EXPECT_EQ(*world.nearest_wall_point({0.5, 5}, 1.0), Vec2(0, 5));    // bounds are walls
    EXPECT_EQ(*world.nearest_wall_point({13, 15}, 1.5), Vec2(14, 15));  // obstacle edges too
}

TEST(World, NearestWallPointMatchesBruteForce) {
    const auto world = box_world();
    for (std::uint32_t k = 0; k < 2000; ++k) {
        const Vec2 p(20 * sim::random_uniform({7, k, 0, sim::RandomPurpose::spawn_x}),
                     20 * sim::random_uniform({7, k, 0, sim::RandomPurpose::spawn_y}));
        double best = 3.0;
        for (const auto& s : world.segments()) {
            best = std::min(best, (sim::closest_point_on_segment(s, p) - p).norm());
        }
        const auto q = world.nearest_wall_point(p, 3.0);
        ASSERT_EQ(q.has_value(), best < 3.0);
        if (q) {
            EXPECT_DOUBLE_EQ((*q - p).norm(), best);
        }
    }
}

TEST(World, MoveDiscStopsAtAWallAndSlides) {
    const auto world = box_world();
    // Heading straight at the wall x = 10 from x = 8, radius 0.5: stops at x = 9.5.
    const auto head_on = world.move_disc({8, 5}, {5, 0}, 0.5);
    EXPECT_TRUE(head_on.touching);
    EXPECT_NEAR(head_on.end.x(), 9.5, 1e-6);
    EXPECT_NEAR(head_on.end.y(), 5.0, 1e-9);
    // At 45 degrees: the normal part is stopped, the tangential part slides.
    const auto slide = world.move_disc({8, 5}, {4, 4}, 0.5);
    EXPECT_NEAR(slide.end.x(), 9.5, 1e-6);
    EXPECT_NEAR(slide.end.y(), 9.0, 1e-6);
    // Free motion.
    const auto free = world.move_disc({5, 5}, {1, 1}, 0.5);
    EXPECT_FALSE(free.touching);
    EXPECT_EQ(free.end, Vec2(6, 6));
}

TEST(World, MoveDiscNeverCrossesAWallWhateverTheSpeed) {
    const auto world = box_world();
    for (double length : {0.1, 1.0, 9.0, 100.0, 1e6}) {
        const auto m = world.move_disc({8, 5}, {length, 0.3 * length}, 0.15);
        EXPECT_LT(m.end.x(), 10.0 - 0.15 + 1e-6) << length;
        EXPECT_TRUE(world.is_free(m.end, 0.15 - 1e-6)) << length;
    }
    // Around the end of the wall is allowed: the wall ends at y = 15.
    const auto around = world.move_disc({9, 17}, {2, 0}, 0.15);
    EXPECT_NEAR(around.end.x(), 11, 1e-12);
}

TEST(World, IsFreeKnowsBoundsWallsAndObstacleInteriors) {
    const auto world = box_world();
    EXPECT_TRUE(world.is_free({5, 5}, 0.5));
    EXPECT_FALSE(world.is_free({0.2, 5}, 0.5));
    EXPECT_FALSE(world.is_free({10.3, 5}, 0.5));
    EXPECT_FALSE(world.is_free({15, 15}, 0.5));  // inside the obstacle, away from its edges
}
