#pragma once
// Robots are solid discs: after a tick's move, the contact solver pushes overlapping robots
// apart, never through a wall, so that no two end a tick closer than two radii (less
// kContactSlop_m). Overlaps are projected out in Jacobi rounds (every robot's push from the same
// positions), so the result depends neither on robot order nor on the number of threads. Robots
// that a crowd still squeezes after kContactRounds rounds do not move this tick: they go back to
// where they started it, where no two overlapped.
#include <cstdint>
#include <span>
#include <vector>

#include "sim/neighbor_grid.hpp"
#include "sim/parallel_for.hpp"
#include "sim/world.hpp"

namespace sim {

// m: the overlap left after resolution, at most; also the worst a tick's start may have.
inline constexpr double kContactSlop_m = 1e-3;
// m: two robots at most 2 radii plus this apart are in contact (touching).
inline constexpr double kTouchMargin_m = 1e-3;
// Jacobi rounds before robots still overlapping are put back.
inline constexpr int kContactRounds = 12;

class ContactSolver {
public:
    // `before`: the centres at the start of the tick, no two closer than 2 * radius -
    // kContactSlop_m. `positions`: the same robots' centres after the move, changed in place so
    // that the same holds for them. `radius` in m, > 0. Returns how many pairs began touching:
    // touching now and not at the start of the tick, each pair counted once.
    std::uint64_t resolve(const World& world, double radius, std::span<const Vec2> before,
                          std::span<Vec2> positions, const ParallelFor& parallel_for);

    // After resolve(), per robot: 1 when it touches another robot.
    std::span<const std::uint8_t> touching() const { return touching_; }
    // After resolve(), per robot: 1 when resolve() moved it.
    std::span<const std::uint8_t> moved() const { return moved_; }

private:
    // One pass over every robot from the same positions: the push that would end its overlaps,
    // whether it overlaps beyond the slop, whether it touches, the contacts it began with
    // higher-numbered robots. Returns whether any robot overlaps beyond the slop.
    bool examine(double radius, std::span<const Vec2> before, std::span<const Vec2> positions,
                 const ParallelFor& parallel_for);

    NeighborGrid grid_;
    std::vector<Vec2> push_;
    std::vector<std::uint8_t> overlapping_, touching_, moved_;
    std::vector<std::uint32_t> began_;
};

}  // namespace sim
