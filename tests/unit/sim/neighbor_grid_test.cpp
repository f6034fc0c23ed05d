// The grid's neighbour search against the all-pairs reference, over many densities.
#include "sim/neighbor_grid.hpp"

#include <gtest/gtest.h>

#include "sim/random.hpp"

using sim::Vec2;

TEST(NeighborGrid, EqualsAllPairsOnRandomSwarmsOfManyDensities) {
    const sim::Box bounds{0, 0, 50, 50};
    std::uint64_t checked_pairs = 0;
    for (int n : {1, 2, 10, 100, 1000, 3000}) {
        for (double radius : {0.3, 1.0, 4.0, 12.0}) {
            std::vector<Vec2> positions;
            for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(n); ++i) {
                // Clustered in a corner for half the cases: uneven density.
                const double extent = (i % 2 == 0) ? 50.0 : 8.0;
                positions.emplace_back(
                    extent * sim::random_uniform({static_cast<std::uint64_t>(n), 1, i,
                                                  sim::RandomPurpose::spawn_x}),
                    extent * sim::random_uniform({static_cast<std::uint64_t>(n), 1, i,
                                                  sim::RandomPurpose::spawn_y}));
            }
            sim::NeighborGrid grid;
            grid.rebuild(positions, bounds, radius);
            for (std::uint32_t i = 0; i < positions.size(); ++i) {
                std::vector<std::uint32_t> expected;
                for (std::uint32_t j = 0; j < positions.size(); ++j) {
                    if (j != i && (positions[j] - positions[i]).squaredNorm() < radius * radius) {
                        expected.push_back(j);
                    }
                }
                ASSERT_EQ(grid.neighbors_within(positions, i, radius), expected)
                    << "n=" << n << " radius=" << radius << " robot=" << i;
                checked_pairs += expected.size();
            }
        }
    }
    EXPECT_GT(checked_pairs, 100000u);  // the cases were not all empty
}

TEST(NeighborGrid, PositionsOnTheEdgesAreFound) {
    const sim::Box bounds{0, 0, 10, 10};
    const std::vector<Vec2> positions = {{0, 0}, {10, 10}, {9.5, 10}, {0.2, 0}};
    sim::NeighborGrid grid;
    grid.rebuild(positions, bounds, 1.0);
    EXPECT_EQ(grid.neighbors_within(positions, 1, 1.0), std::vector<std::uint32_t>{2});
    EXPECT_EQ(grid.neighbors_within(positions, 0, 1.0), std::vector<std::uint32_t>{3});
}
