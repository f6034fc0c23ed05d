#pragma once
// Robots are solid discs: after a tick's move, the contact solver pushes overlapping robots
// apart, never through a wall, so that no two end a tick closer than two radii (less
// kContactSlop_m). Overlaps are projected out in Jacobi rounds (every robot's push from the same
// positions), so the result depends neither on robot order nor on the number of threads. Robots
// that a crowd still squeezes after kContactRounds rounds do not move this tick: they go back to
// where they started it, where no two overlapped.
//
// Only the first round looks at every robot. A later round re-examines the robots whose result
// can have changed: those that moved and those near where a moved robot was or is. Any other
// robot had no push (else it would have moved), and its neighbourhood is as it was, so its
// result is what the full pass would compute again: the outcome is the same, bit for bit.
#include <compare>
#include <cstdint>
#include <optional>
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

// Two robots that began touching in a tick, a < b.
struct ContactPair {
    std::uint32_t a = 0, b = 0;
    auto operator<=>(const ContactPair&) const = default;
};

class ContactSolver {
public:
    // `before`: the centres at the start of the tick, no two closer than 2 * radius -
    // kContactSlop_m. `positions`: the same robots' centres after the move, changed in place so
    // that the same holds for them. `radius` in m, > 0. Returns how many pairs began touching:
    // touching now and not at the start of the tick, each pair counted once.
    std::uint64_t resolve(const World& world, double radius, std::span<const Vec2> before,
                          std::span<Vec2> positions, const ParallelFor& parallel_for);

    // Indexes robots over `bounds` (m, holding every robot) with a cell that depends on the
    // robot count alone, instead of over the robots' extent: a robot's candidates are then
    // visited in an order that robots far from it cannot change (a swarm with groups).
    void fix_grid(const Box& bounds) { fixed_bounds_ = bounds; }

    // After resolve(), per robot: 1 when it touches another robot.
    std::span<const std::uint8_t> touching() const { return touching_; }
    // After resolve(), per robot: 1 when resolve() moved it.
    std::span<const std::uint8_t> moved() const { return moved_; }
    // After resolve(), with the same radius, `before` and `positions`: the pairs (i < j) that
    // began touching, ascending; as many as resolve() counted. Costs a neighbour search for each
    // robot that began a contact, none for the others.
    void began_pairs(double radius, std::span<const Vec2> before, std::span<const Vec2> positions,
                     std::vector<ContactPair>& out) const;

private:
    // Rebuilds the grid over `positions`, then for every robot (`all`) or for those that the
    // last apply_pushes can have changed (list_affected), from the same positions: the push that
    // would end its overlaps, whether it overlaps beyond the slop, whether it touches, the contacts
    // it began with higher-numbered robots. Returns whether any robot overlaps beyond the slop.
    bool examine(double radius, std::span<const Vec2> before, std::span<const Vec2> positions,
                 const ParallelFor& parallel_for, bool all);
    // Rebuilds the grid and the slot copies over `positions`.
    void index_positions(double radius, std::span<const Vec2> before,
                         std::span<const Vec2> positions, const ParallelFor& parallel_for);
    // Brings the grid and the slot copies up to date with the last apply_pushes, giving what
    // index_positions would; false (nothing done) when the bounding box may have changed.
    bool follow_pushes(std::span<const Vec2> positions);
    // Robot i, at p now and at p_before when the tick began; returns whether it overlaps.
    bool examine_robot(std::uint32_t i, const Vec2& p, const Vec2& p_before, double radius);
    // Moves every robot with a push; lists them in moved_now_ (their old places in moved_from_).
    void apply_pushes(const World& world, double radius, std::span<Vec2> positions,
                      const ParallelFor& parallel_for);
    // robots_ := the robots that moved, and every robot within a cell of where one was or is.
    void list_affected(std::span<const Vec2> positions);

    NeighborGrid grid_;
    std::vector<Vec2> push_;
    std::vector<std::uint8_t> overlapping_, touching_, moved_;
    std::vector<std::uint32_t> began_;
    std::vector<std::uint32_t> beginners_;  // the robots with a contact in began_, ascending
    std::vector<std::uint32_t> moved_now_, robots_;
    std::vector<Vec2> moved_from_;
    std::vector<Vec2> slot_positions_, slot_before_;  // positions and before, in grid slot order
    std::span<const std::uint32_t> examined_;         // the robots the last examine() looked at
    std::int64_t overlapping_count_ = 0;              // robots whose overlapping_ flag is set
    Box robots_box_;  // the bounding box of the positions the grid was built over
    std::vector<std::uint8_t> listed_;
    std::optional<Box> fixed_bounds_;
};

}  // namespace sim
