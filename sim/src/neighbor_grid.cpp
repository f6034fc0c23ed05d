#include "sim/neighbor_grid.hpp"

#include <algorithm>
#include <cmath>

namespace sim {

void NeighborGrid::rebuild(std::span<const Vec2> positions, const Box& bounds, double cell_m,
                           const ParallelFor& parallel_for) {
    constexpr double kMaxCells = 4.0e6;
    bounds_ = bounds;
    cell_ = std::max(cell_m, std::sqrt(bounds.width() * bounds.height() / kMaxCells));
    nx_ = std::max(1, static_cast<int>(std::ceil(bounds.width() / cell_)));
    ny_ = std::max(1, static_cast<int>(std::ceil(bounds.height() / cell_)));
    const std::size_t cells = static_cast<std::size_t>(nx_) * ny_;

    start_.assign(cells + 1, 0);
    cell_of_.resize(positions.size());
    run_ranges(parallel_for, positions.size(), [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            cell_of_[i] = static_cast<std::uint32_t>(cell_y(positions[i].y()) * nx_ +
                                                     cell_x(positions[i].x()));
        }
    });
    for (const std::uint32_t c : cell_of_)
        ++start_[c + 1];
    for (std::size_t c = 0; c < cells; ++c)
        start_[c + 1] += start_[c];
    items_.resize(positions.size());
    slot_of_.resize(positions.size());
    next_.assign(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < positions.size(); ++i) {
        const std::uint32_t slot = next_[cell_of_[i]]++;
        items_[slot] = static_cast<std::uint32_t>(i);
        slot_of_[i] = slot;
    }
}

NeighborGrid::SlotMove NeighborGrid::relocate(std::uint32_t i, const Vec2& p) {
    const auto old_cell = cell_of_[i];
    const auto new_cell = static_cast<std::uint32_t>(cell_y(p.y()) * nx_ + cell_x(p.x()));
    const std::uint32_t from = slot_of_[i];
    if (new_cell == old_cell)
        return {from, from};
    // A cell's robots stay in index order: i goes where it would sort among the new cell's.
    const auto cell_begin = items_.begin() + start_[new_cell];
    const auto cell_end = items_.begin() + start_[new_cell + 1];
    auto to =
        static_cast<std::uint32_t>(std::lower_bound(cell_begin, cell_end, i) - items_.begin());
    if (new_cell > old_cell) {
        --to;  // the slots after `from` shift down by one
        for (std::uint32_t c = old_cell + 1; c <= new_cell; ++c)
            --start_[c];
    } else {
        for (std::uint32_t c = new_cell + 1; c <= old_cell; ++c)
            ++start_[c];
    }
    const SlotMove move{from, to};
    move_slot(items_, move);
    for (std::uint32_t k = std::min(from, to); k <= std::max(from, to); ++k)
        slot_of_[items_[k]] = k;
    cell_of_[i] = new_cell;
    return move;
}

std::vector<std::uint32_t> NeighborGrid::neighbors_within(std::span<const Vec2> positions,
                                                          std::uint32_t i, double radius) const {
    std::vector<std::uint32_t> out;
    const double r2 = radius * radius;
    for_each_candidate(positions[i], [&](std::uint32_t j) {
        if (j != i && (positions[j] - positions[i]).squaredNorm() < r2)
            out.push_back(j);
    });
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace sim
