#pragma once
// A uniform grid over robot positions, rebuilt every tick (counting sort, no allocation once
// warm), so that finding the robots within r of one robot costs O(local density), not O(N).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "sim/geometry.hpp"
#include "sim/parallel_for.hpp"

namespace sim {

class NeighborGrid {
public:
    // Buckets `positions` (all inside `bounds`, or clamped to its edge cells) into square cells
    // of side `cell_m` (> 0). The grid keeps at most ~4M cells, growing the cells if needed.
    // `parallel_for` (optional) spreads the per-robot part; the result does not depend on it.
    void rebuild(std::span<const Vec2> positions, const Box& bounds, double cell_m,
                 const ParallelFor& parallel_for = {});

    // Calls visit(j) for every robot j in the 3 x 3 cells around `p`: a superset of those within
    // the cell size of p. Order: by cell row, cell column, then robot index.
    template <class Visit>
    void for_each_candidate(const Vec2& p, Visit&& visit) const {
        for_each_candidate_slot(p, [&](std::uint32_t slot) { visit(items_[slot]); });
    }

    // The same, but visits slots: robot items()[slot]. Robots of a cell have consecutive slots,
    // so data laid out by slot (see items()) is read in order, which is what keeps large
    // swarms out of cache misses.
    template <class Visit>
    void for_each_candidate_slot(const Vec2& p, Visit&& visit) const {
        for_each_candidate_row(p, [&](std::uint32_t first, std::uint32_t last) {
            for (std::uint32_t k = first; k < last; ++k)
                visit(k);
        });
    }

    // The same slots as runs: visit(first, last) for slots [first, last), one run per row of
    // the 3 x 3 cells (a row's cells are adjacent, so are their slots), rows in ascending order.
    template <class Visit>
    void for_each_candidate_row(const Vec2& p, Visit&& visit) const {
        const int cx = cell_x(p.x()), cy = cell_y(p.y());
        for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, ny_ - 1); ++y) {
            const std::size_t row = static_cast<std::size_t>(y) * nx_;
            const std::size_t first = row + std::max(cx - 1, 0);
            const std::size_t last = row + std::min(cx + 1, nx_ - 1);
            visit(start_[first], start_[last + 1]);
        }
    }

    // The robots strictly within `radius` (<= the cell size) of robot `i`, excluding i, in
    // ascending index order. For tests and tools; the simulation uses for_each_candidate.
    std::vector<std::uint32_t> neighbors_within(std::span<const Vec2> positions, std::uint32_t i,
                                                double radius) const;

    // The robot in each slot, and the slot of each robot.
    std::span<const std::uint32_t> items() const { return items_; }
    std::uint32_t slot_of(std::uint32_t robot) const { return slot_of_[robot]; }

    // Where robot `i` moves to `p`, the grid becomes what rebuild() over the new positions with
    // the same bounds and cell size would give (p must lie in the bounds). The robot's slot
    // moves from `from` to `to` and the slots between shift by one towards `from`: data laid
    // out by slot follows with move_slot(data, move). Costs the cells and slots between the
    // old and new cell, a few rows for a small move.
    struct SlotMove {
        std::uint32_t from, to;
    };
    SlotMove relocate(std::uint32_t i, const Vec2& p);

private:
    // Inline: every candidate query asks both, and the call cost showed in profiles.
    int cell_x(double x) const {
        return std::clamp(static_cast<int>(std::floor((x - bounds_.x0) / cell_)), 0, nx_ - 1);
    }
    int cell_y(double y) const {
        return std::clamp(static_cast<int>(std::floor((y - bounds_.y0) / cell_)), 0, ny_ - 1);
    }

    Box bounds_;
    double cell_ = 1.0;
    int nx_ = 1, ny_ = 1;
    std::vector<std::uint32_t> cell_of_;
    std::vector<std::uint32_t> start_;  // start_[c] .. start_[c + 1]: robots of cell c in items_
    std::vector<std::uint32_t> items_;
    std::vector<std::uint32_t> slot_of_;
    std::vector<std::uint32_t> next_;  // fill cursor per cell during rebuild
};

// Applies a NeighborGrid::SlotMove to data laid out by slot.
template <class T>
void move_slot(std::vector<T>& data, NeighborGrid::SlotMove move) {
    const auto at = [&](std::uint32_t slot) { return data.begin() + slot; };
    if (move.from < move.to)
        std::rotate(at(move.from), at(move.from + 1), at(move.to + 1));
    else if (move.to < move.from)
        std::rotate(at(move.to), at(move.from), at(move.from + 1));
}

}  // namespace sim
