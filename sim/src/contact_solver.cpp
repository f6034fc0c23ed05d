#include "sim/contact_solver.hpp"

#include <algorithm>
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

void ContactSolver::examine_robot(std::uint32_t i, double radius, std::span<const Vec2> before,
                                  std::span<const Vec2> positions) {
    const double diameter = 2.0 * radius;
    const double contact = diameter + kTouchMargin_m;
    const double contact2 = contact * contact, diameter2 = diameter * diameter;
    Vec2 push = Vec2::Zero();
    bool overlapping = false, touching = false;
    std::uint32_t began = 0;
    grid_.for_each_candidate(positions[i], [&](std::uint32_t j) {
        const Vec2 offset = positions[i] - positions[j];
        const double d2 = offset.squaredNorm();
        if (j == i || d2 >= contact2)
            return;
        touching = true;
        if (j > i && (before[i] - before[j]).squaredNorm() >= contact2)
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
}

bool ContactSolver::examine(double radius, std::span<const Vec2> before,
                            std::span<const Vec2> positions, const ParallelFor& parallel_for,
                            bool all) {
    const std::size_t n = positions.size();
    const double contact = 2.0 * radius + kTouchMargin_m;
    Box extent = bounding_box(positions);
    extent.x1 = std::max(extent.x1, extent.x0 + contact);
    extent.y1 = std::max(extent.y1, extent.y0 + contact);
    grid_.rebuild(positions, extent, contact_cell(positions, extent, contact));
    if (all) {
        push_.resize(n);
        overlapping_.resize(n);
        touching_.resize(n);
        began_.resize(n);
        run_ranges(parallel_for, n, [&](std::size_t begin, std::size_t end) {
            for (std::size_t i = begin; i < end; ++i)
                examine_robot(static_cast<std::uint32_t>(i), radius, before, positions);
        });
    } else {
        list_affected(positions);
        run_ranges(parallel_for, robots_.size(), [&](std::size_t begin, std::size_t end) {
            for (std::size_t k = begin; k < end; ++k)
                examine_robot(robots_[k], radius, before, positions);
        });
    }
    return std::any_of(overlapping_.begin(), overlapping_.end(), [](std::uint8_t o) { return o; });
}

void ContactSolver::apply_pushes(const World& world, double radius, std::span<Vec2> positions,
                                 const ParallelFor& parallel_for) {
    moved_now_.clear();
    moved_from_.clear();
    for (std::size_t i = 0; i < positions.size(); ++i) {
        if (push_[i].x() != 0.0 || push_[i].y() != 0.0) {
            moved_now_.push_back(static_cast<std::uint32_t>(i));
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
    for (std::uint32_t b : began_)
        began += b;
    return began;
}

}  // namespace sim
