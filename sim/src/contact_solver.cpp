#include "sim/contact_solver.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>

namespace sim {
namespace {

// Cells no smaller than the contact distance (so the 3 x 3 cells around a robot hold every
// robot it can touch), and about four to a robot in a sparse swarm, so that a spread-out
// swarm does not pay for millions of empty cells.
double contact_cell(std::span<const Vec2> positions, const Box& extent, double contact) {
    const double area = extent.width() * extent.height();
    return std::max(contact, 0.5 * std::sqrt(area / static_cast<double>(positions.size())));
}

}  // namespace

bool ContactSolver::examine_robot(std::uint32_t i, const Vec2& p, const Vec2& p_before,
                                  double radius) {
    const double diameter = 2.0 * radius;
    const double contact = diameter + kTouchMargin_m;
    const double contact2 = contact * contact, diameter2 = diameter * diameter;
    const auto items = grid_.items();
    Vec2 push = Vec2::Zero();
    bool overlapping = false, touching = false;
    std::uint32_t began = 0;
    grid_.for_each_candidate_slot(p, [&](std::uint32_t k) {
        const std::uint32_t j = items[k];
        const Vec2 offset = p - slot_positions_[k];
        const double d2 = offset.squaredNorm();
        if (j == i || d2 >= contact2)
            return;
        touching = true;
        if (j > i && (p_before - slot_before_[k]).squaredNorm() >= contact2)
            ++began;
        if (d2 >= diameter2)
            return;
        const double d = std::sqrt(d2);
        // Two robots on the same spot part along x, the lower index to the left.
        const Vec2 normal = d > 0.0 ? Vec2(offset / d) : Vec2(i < j ? -1.0 : 1.0, 0.0);
        push += 0.5 * (diameter - d) * normal;
        overlapping = overlapping || d < diameter - kContactSlop_m;
    });
    push_[i] = push;
    overlapping_[i] = overlapping;
    touching_[i] = touching;
    began_[i] = began;
    return overlapping;
}

bool ContactSolver::examine(double radius, std::span<const Vec2> before,
                            std::span<const Vec2> positions, const ParallelFor& parallel_for,
                            bool all) {
    const std::size_t n = positions.size();
    if (all || !follow_pushes(positions))
        index_positions(radius, before, positions, parallel_for);
    const auto items = grid_.items();
    // Counted per range, and for a re-examined robot as the change of its flag, so that no pass
    // over every robot is needed to know whether any overlaps.
    std::atomic<std::int64_t> overlapping_change = 0;
    if (all) {
        push_.resize(n);
        overlapping_.resize(n);
        touching_.resize(n);
        began_.resize(n);
        overlapping_count_ = 0;
        // In slot order too; each robot's result depends on the positions only.
        run_ranges(parallel_for, n, [&](std::size_t begin, std::size_t end) {
            std::int64_t count = 0;
            for (std::size_t k = begin; k < end; ++k)
                count += examine_robot(items[k], slot_positions_[k], slot_before_[k], radius);
            overlapping_change += count;
        });
        examined_ = std::span<const std::uint32_t>(items);
    } else {
        list_affected(positions);
        run_ranges(parallel_for, robots_.size(), [&](std::size_t begin, std::size_t end) {
            std::int64_t change = 0;
            for (std::size_t k = begin; k < end; ++k) {
                const std::uint32_t i = robots_[k];
                change -= overlapping_[i];
                change += examine_robot(i, positions[i], before[i], radius);
            }
            overlapping_change += change;
        });
        examined_ = robots_;
    }
    overlapping_count_ += overlapping_change;
    return overlapping_count_ > 0;
}

void ContactSolver::index_positions(double radius, std::span<const Vec2> before,
                                    std::span<const Vec2> positions,
                                    const ParallelFor& parallel_for) {
    const std::size_t n = positions.size();
    const double contact = 2.0 * radius + kTouchMargin_m;
    robots_box_ = bounding_box(positions);
    Box extent = fixed_bounds_.value_or(robots_box_);
    extent.x1 = std::max(extent.x1, extent.x0 + contact);
    extent.y1 = std::max(extent.y1, extent.y0 + contact);
    grid_.rebuild(positions, extent, contact_cell(positions, extent, contact), parallel_for);
    // Copies in slot order: a robot's candidates are then read from consecutive memory.
    const auto items = grid_.items();
    slot_positions_.resize(n);
    slot_before_.resize(n);
    run_ranges(parallel_for, n, [&](std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) {
            slot_positions_[k] = positions[items[k]];
            slot_before_[k] = before[items[k]];
        }
    });
}

bool ContactSolver::follow_pushes(std::span<const Vec2> positions) {
    // The bounding box, hence the grid's bounds and cell size, is unchanged unless a robot left
    // it or one on its edge moved.
    const Box& box = robots_box_;
    for (std::size_t k = 0; k < moved_now_.size(); ++k) {
        const Vec2& from = moved_from_[k];
        const Vec2& to = positions[moved_now_[k]];
        if (from.x() == box.x0 || from.x() == box.x1 || from.y() == box.y0 || from.y() == box.y1 ||
            !box.contains(to)) {
            return false;
        }
    }
    for (const std::uint32_t i : moved_now_) {
        const NeighborGrid::SlotMove move = grid_.relocate(i, positions[i]);
        move_slot(slot_positions_, move);
        move_slot(slot_before_, move);
        slot_positions_[move.to] = positions[i];
    }
    return true;
}

void ContactSolver::apply_pushes(const World& world, double radius, std::span<Vec2> positions,
                                 const ParallelFor& parallel_for) {
    moved_now_.clear();
    moved_from_.clear();
    // Only an examined robot can have a push: any other had none at its last examination, and
    // nothing near it has moved since. The order of moved_now_ changes no result.
    for (const std::uint32_t i : examined_) {
        if (push_[i].x() != 0.0 || push_[i].y() != 0.0) {
            moved_now_.push_back(i);
            moved_from_.push_back(positions[i]);
        }
    }
    run_ranges(parallel_for, moved_now_.size(), [&](std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) {
            const std::uint32_t i = moved_now_[k];
            positions[i] = world.move_disc(positions[i], push_[i], radius).end;
            moved_[i] = 1;
        }
    });
}

void ContactSolver::list_affected(std::span<const Vec2> positions) {
    listed_.resize(positions.size());
    robots_.clear();
    auto list = [&](std::uint32_t i) {
        if (!listed_[i]) {
            listed_[i] = 1;
            robots_.push_back(i);
        }
    };
    // The grid holds the new positions and its cells are no smaller than the contact distance:
    // the 3 x 3 cells around a place hold every robot within contact of it.
    for (std::size_t k = 0; k < moved_now_.size(); ++k) {
        list(moved_now_[k]);
        grid_.for_each_candidate(moved_from_[k], list);
        grid_.for_each_candidate(positions[moved_now_[k]], list);
    }
    for (const std::uint32_t i : robots_)
        listed_[i] = 0;
}

std::uint64_t ContactSolver::resolve(const World& world, double radius,
                                     std::span<const Vec2> before, std::span<Vec2> positions,
                                     const ParallelFor& parallel_for) {
    const std::size_t n = positions.size();
    moved_.assign(n, 0);
    bool overlapping = examine(radius, before, positions, parallel_for, true);
    for (int round = 0; overlapping && round < kContactRounds; ++round) {
        apply_pushes(world, radius, positions, parallel_for);
        overlapping = examine(radius, before, positions, parallel_for, false);
    }
    // A crowd still squeezed: its robots stay where they began the tick, where none overlapped.
    // Each pass puts at least one more robot back, so this ends.
    while (overlapping) {
        bool put_back = false;
        for (std::size_t i = 0; i < n; ++i) {
            if (overlapping_[i] && positions[i] != before[i]) {
                positions[i] = before[i];
                moved_[i] = 1;
                put_back = true;
            }
        }
        if (!put_back)
            break;  // the tick began with an overlap (a state from elsewhere): nothing to undo
        overlapping = examine(radius, before, positions, parallel_for, true);
    }
    std::uint64_t began = 0;
    beginners_.clear();
    for (std::uint32_t i = 0; i < n; ++i) {
        began += began_[i];
        if (began_[i])
            beginners_.push_back(i);
    }
    return began;
}

void ContactSolver::began_pairs(double radius, std::span<const Vec2> before,
                                std::span<const Vec2> positions,
                                std::vector<ContactPair>& out) const {
    out.clear();
    const double contact = 2.0 * radius + kTouchMargin_m;
    const double contact2 = contact * contact;
    for (std::uint32_t i : beginners_) {
        grid_.for_each_candidate(positions[i], [&](std::uint32_t j) {
            if (j > i && (positions[j] - positions[i]).squaredNorm() < contact2 &&
                (before[j] - before[i]).squaredNorm() >= contact2)
                out.push_back({i, j});
        });
    }
    std::sort(out.begin(), out.end());
}

}  // namespace sim
