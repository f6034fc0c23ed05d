// The grid's neighbour search against the all-pairs reference, over many densities.
#include "sim/neighbor_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>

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

// Every slot and every candidate run, compared between two grids.
void expect_same_grid(const sim::NeighborGrid& a, const sim::NeighborGrid& b,
                      const std::vector<Vec2>& probes) {
    ASSERT_TRUE(std::ranges::equal(a.items(), b.items()));
    for (std::uint32_t i = 0; i < a.items().size(); ++i)
        ASSERT_EQ(a.slot_of(i), b.slot_of(i));
    for (const Vec2& p : probes) {
        std::vector<std::pair<std::uint32_t, std::uint32_t>> runs_a, runs_b;
        a.for_each_candidate_row(
            p, [&](std::uint32_t f, std::uint32_t l) { runs_a.emplace_back(f, l); });
        b.for_each_candidate_row(
            p, [&](std::uint32_t f, std::uint32_t l) { runs_b.emplace_back(f, l); });
        ASSERT_EQ(runs_a, runs_b);
    }
}

TEST(NeighborGrid, RelocatingRobotsGivesWhatARebuildGives) {
    const sim::Box bounds{0, 0, 20, 20};
    std::vector<Vec2> positions, data;
    for (std::uint32_t i = 0; i < 500; ++i) {
        positions.emplace_back(20 * sim::random_uniform({7, 0, i, sim::RandomPurpose::spawn_x}),
                               20 * sim::random_uniform({7, 0, i, sim::RandomPurpose::spawn_y}));
    }
    sim::NeighborGrid moved;
    moved.rebuild(positions, bounds, 1.0);
    // Data laid out by slot, to follow the moves as the contact solver's copies do.
    for (std::uint32_t robot : moved.items())
        data.push_back(positions[robot]);
    int moved_up = 0, moved_down = 0;
    for (std::uint32_t step = 1; step <= 2000; ++step) {
        const std::uint32_t i = step * 7919 % 500;
        // Small moves (most stay in their cell) and jumps across the grid.
        const double reach = step % 5 == 0 ? 20.0 : 0.6;
        const Vec2 shift(
            reach * (sim::random_uniform({8, step, i, sim::RandomPurpose::spawn_x}) - 0.5),
            reach * (sim::random_uniform({8, step, i, sim::RandomPurpose::spawn_y}) - 0.5));
        const Vec2 to = (positions[i] + shift).cwiseMax(Vec2(0, 0)).cwiseMin(Vec2(20, 20));
        const auto move = moved.relocate(i, to);
        sim::move_slot(data, move);
        data[move.to] = to;
        moved_up += move.to > move.from;
        moved_down += move.to < move.from;
        positions[i] = to;
        if (step % 250 == 0) {
            sim::NeighborGrid rebuilt;
            rebuilt.rebuild(positions, bounds, 1.0);
            expect_same_grid(moved, rebuilt, positions);
            for (std::uint32_t k = 0; k < data.size(); ++k)
                ASSERT_EQ(data[k], positions[rebuilt.items()[k]]) << "slot " << k;
        }
    }
    EXPECT_GT(moved_up, 200);  // the moves did cross cells, both ways
    EXPECT_GT(moved_down, 200);
}
