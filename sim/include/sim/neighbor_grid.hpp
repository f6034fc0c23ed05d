#pragma once
// A uniform grid over robot positions, rebuilt every tick (counting sort, no allocation once
// warm), so that finding the robots within r of one robot costs O(local density), not O(N).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "sim/geometry.hpp"

namespace sim {

class NeighborGrid {
public:
    // Buckets `positions` (all inside `bounds`, or clamped to its edge cells) into square cells
    // of side `cell_m` (> 0). The grid keeps at most ~4M cells, growing the cells if needed.
    void rebuild(std::span<const Vec2> positions, const Box& bounds, double cell_m);

    // Calls visit(j) for every robot j in the 3 x 3 cells around `p`: a superset of those within
    // the cell size of p. Order: by cell row, cell column, then robot index.
    template <class Visit>
    void for_each_candidate(const Vec2& p, Visit&& visit) const {
        for_each_candidate_slot(p, [&](std::uint32_t slot) { visit(items_[slot]); });
    }

    // The same, but visits slots: robot items()[slot]. Robots of a cell have consecutive slots,
    // so data laid out by slot (see robot_at_slot) is read in order, which is what keeps large
    // swarms out of cache misses.
    template <class Visit>
    void for_each_candidate_slot(const Vec2& p, Visit&& visit) const {
        const int cx = cell_x(p.x()), cy = cell_y(p.y());
        for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, ny_ - 1); ++y) {
            const std::size_t row = static_cast<std::size_t>(y) * nx_;
            const std::size_t first = row + std::max(cx - 1, 0);
            const std::size_t last = row + std::min(cx + 1, nx_ - 1);
            for (std::uint32_t k = start_[first]; k < start_[last + 1]; ++k)
                visit(k);
        }
    }

    // The robots strictly within `radius` (<= the cell size) of robot `i`, excluding i, in
    // ascending index order. For tests and tools; the simulation uses for_each_candidate.
    std::vector<std::uint32_t> neighbors_within(std::span<const Vec2> positions, std::uint32_t i,
                                                double radius) const;

    // The robot in each slot.
    std::span<const std::uint32_t> items() const { return items_; }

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
    std::vector<std::uint32_t> next_;  // fill cursor per cell during rebuild
};

}  // namespace sim
